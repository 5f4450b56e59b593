//! Prints the block variants this crate was built with, as JSON lines
//! (`{"name": …, "module": …, "params": {…}}`), for the block stage of
//! `scripts/mutants --rtl`: a mutant of a module instance is run through
//! the block tests of the variants whose parameters are the instance's.

fn main() {
    for v in amrcomp_cosim::BLOCKS {
        let params: Vec<String> = v.params.iter().map(|(k, val)| format!("\"{k}\": {val}")).collect();
        println!("{{\"name\": \"{}\", \"module\": \"{}\", \"params\": {{{}}}}}", v.name, v.module, params.join(", "));
    }
}
