<testsuites name="results">
  <testsuite name="all" package="all">
    <property name="random_seed" value="1797301084" />
    <testcase name="golden_vectors" classname="test_golden" file="/work/main/hdl/tb/cocotb/test_golden.py" lineno="47" time="5.769948959350586" sim_time_ns="479965.001" ratio_time="83183.57829182956" />
  </testsuite>
</testsuites>
