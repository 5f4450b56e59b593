fn main() {
    let mut c = amrcomp_model::fxp::PipelineConfig::default();
    println!("default {:.6}", c.angle_error_bound_deg());
    c.angle_bits = 12; println!("12 bit {:.6}", c.angle_error_bound_deg());
    c.angle_bits = 16; println!("16 bit {:.6}", c.angle_bits);
    println!("16 bit {:.6}", c.angle_error_bound_deg());
    c.angle_bits = 20; c.cordic_iterations = 10; println!("10 it {:.6}", c.angle_error_bound_deg());
    c.cordic_iterations = 15; println!("15 it {:.6}", c.angle_error_bound_deg());
    c.cordic_iterations = 4; println!("4 it {:.6}", c.angle_error_bound_deg());
}
