<testsuites name="results">
  <testsuite name="all" package="all">
    <property name="random_seed" value="1797294518" />
    <testcase name="golden_vectors" classname="test_golden" file="/work/main/hdl/tb/cocotb/test_golden.py" lineno="47" time="5.337342977523804" sim_time_ns="479965.001" ratio_time="89925.83070287794">
      <failure message="Test failed with RANDOM_SEED=1797294518" />
    </testcase>
  </testsuite>
</testsuites>
