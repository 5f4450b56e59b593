use amrcomp_cosim::Hdl;
use amrcomp_model::fxp::FxCalibrator;
use amrcomp_model::SensorSpec;
fn main() {
    let name = std::env::args().nth(1).unwrap_or("default".into());
    let mut hdl = Hdl::new(&name).unwrap();
    let cfg = hdl.config().clone();
    let s = SensorSpec::simple(2e-3, -1e-3, 0.06, 0.052, 1997.0, 1e6, 20000);
    let tr = s.simulate().unwrap().trace;
    let adc = cfg.adc();
    let mut m = FxCalibrator::new(cfg.clone()).unwrap();
    for i in 0..tr.len() {
        let (x, y) = (adc.code(tr.vout1[i]), adc.code(tr.vout2[i]));
        let e = m.step(x, y);
        let c = hdl.cycle(true, x, y, true);
        let o = c.output;
        let hf = hdl.factors();
        let mf = m.factors();
        if e.status & 2 != 0 {
            println!("{i}: model {:?}\n      hdl   {:?}\n   status m {:#x} h {:?}", mf, hf, e.status, o.map(|o| o.status));
        }
        if i > 4000 { break; }
    }
}
