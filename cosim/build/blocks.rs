//! Block-level builds: single RTL modules Verilated on their own, each with
//! a generated extern "C" shim that sets and reads its ports by index, for
//! the block tests of `tests/blocks.rs` (each module against its model
//! twin). A variant's parameters are small constants (exhaustive tests) or
//! the default configuration's widths, read from its generated header, so
//! no width is typed twice.

use std::collections::BTreeMap;
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

use super::{fail, files_with_ext};

/// A module built with one set of parameters.
struct Variant {
    name: &'static str,
    module: &'static str,
    params: Vec<(&'static str, i64)>,
    /// Parameters that are not integers (the CORDIC's atan table), as
    /// Verilog literals.
    literals: Vec<(&'static str, String)>,
}

/// The integer localparams of a generated header, and its sized decimal
/// ones (`localparam [CompW:0] NoiseStep = 24'd52432;`) as their values.
fn header_params(text: &str) -> BTreeMap<String, i64> {
    text.lines()
        .filter_map(|l| {
            let l = l.trim();
            let rest = match l.strip_prefix("localparam integer ") {
                Some(r) => r,
                None => l.strip_prefix("localparam [")?.split_once("] ")?.1,
            };
            let (name, v) = rest.split_once(" = ")?;
            let v = v.split(';').next()?.trim();
            let v = v.split_once("'d").map_or(v, |(_, d)| d);
            Some((name.to_string(), v.parse().ok()?))
        })
        .collect()
}

fn variants(h: &BTreeMap<String, i64>, rtl: &Path, header: &str) -> Vec<Variant> {
    let p = |n: &str| *h.get(n).unwrap_or_else(|| fail(&format!("header: no localparam {n}")));
    let v = |name, module, params: Vec<(&'static str, i64)>| Variant { name, module, params, literals: vec![] };
    // The accumulators' points, anchors and sums: small, and the header's.
    let acc_small: Vec<(&'static str, i64)> = vec![
        ("PointW", 5),
        ("AnchorDecim", 1),
        ("AnchorSlots", 1),
        ("AccTriNumW", 40),
        ("AccTriDenW", 30),
        ("AccPairNumW", 44),
        ("AccPairDenW", 30),
    ];
    let acc_cfg: Vec<(&'static str, i64)> =
        ["PointW", "AnchorDecim", "AnchorSlots", "AccTriNumW", "AccTriDenW", "AccPairNumW", "AccPairDenW"]
            .into_iter()
            .map(|n| (n, p(n)))
            .collect();
    let no_den = |ps: &[(&'static str, i64)]| -> Vec<(&'static str, i64)> {
        ps.iter().copied().filter(|(n, _)| !n.ends_with("DenW")).collect()
    };
    vec![
        v("divider_small", "divider", vec![("DenW", 5), ("QuotW", 6)]),
        v("divider_cfg", "divider", vec![("DenW", p("DivDenW")), ("QuotW", p("DivQW"))]),
        v("isqrt_small", "isqrt", vec![("RootW", 5)]),
        v("isqrt_cfg", "isqrt", vec![("RootW", p("SqrtW"))]),
        v("rss_small", "round_sat_shr", vec![("InW", 8), ("Shift", 3), ("OutW", 5)]),
        v("rss_point", "round_sat_shr", vec![("InW", p("CompW")), ("Shift", p("EstDrop")), ("OutW", p("PointW"))]),
        v(
            "rss_gain",
            "round_sat_shr",
            vec![("InW", 2 * p("FoldMulW")), ("Shift", p("GainShift")), ("OutW", p("CompW"))],
        ),
        // The solver's A² (s·W.t², MulPW bits, by ShiftA2 to RW bits,
        // unsigned): one of its own roundings, at widths the header holds.
        v(
            "rss_a2",
            "round_sat_shr",
            vec![("InW", p("MulPW")), ("Shift", p("ShiftA2")), ("OutW", p("RW")), ("OutSigned", 0)],
        ),
        // The solver's register file at 2-bit addresses and 5-bit words (port
        // b 3 bits), and as solver.v instantiates it: 16 words of the seed's
        // SeedNW bits.
        v("regfile_small", "regfile", vec![("Width", 5), ("WidthB", 3), ("AddrW", 2)]),
        v("regfile_cfg", "regfile", vec![("Width", p("SeedNW")), ("WidthB", p("SeedNW")), ("AddrW", 4)]),
        v("gain_mul_small", "gain_mul", vec![("InW", 5), ("GainW", 4), ("Shift", 3), ("OutW", 4)]),
        v(
            "gain_mul_cfg",
            "gain_mul",
            vec![("InW", p("XcW")), ("GainW", p("GainW")), ("Shift", p("GainShift")), ("OutW", p("CompW"))],
        ),
        v(
            "offset_sub_cfg",
            "offset_sub",
            vec![("InW", p("AdcBits")), ("OffsetW", p("OffsetW")), ("OffsetFrac", p("OffsetFrac")), ("OutW", p("XcW"))],
        ),
        v("sector_sel_small", "sector_sel", vec![("InW", 5)]),
        v("sector_sel_cfg", "sector_sel", vec![("InW", p("CompW"))]),
        v("coverage_cfg", "coverage", vec![]),
        // sequencer: short ticks and windows (closing by coverage and at the
        // last tick), the same with Coarse, the configured lengths, and the
        // longest window (255 ticks) on 2-sample ticks; the status bits from
        // the header.
        seq(h, "seq_small", 2, 3, 4, 0),
        seq(h, "seq_coarse", 2, 3, 4, 1),
        seq(h, "seq_cfg", p("PosW"), p("WindowLen"), p("MaxWindowTicks"), p("Coarse")),
        seq(h, "seq_long", 2, 2, 255, 0),
        // factor_regs at 3-bit offsets with ramps of up to 8 LSB a tick (the
        // saturation reached often), and at the configured widths.
        v(
            "factor_regs_small",
            "factor_regs",
            vec![
                ("OffsetW", 3),
                ("GainW", 4),
                ("TW", 4),
                ("RW", 5),
                ("DriftOW", 20),
                ("DriftAW", 6),
                ("RampFrac", p("RampFrac")),
                ("DetectW", p("DetectW")),
                ("InitG", 5),
                ("InitT", 6),
                ("InitR", 7),
            ],
        ),
        v(
            "factor_regs_cfg",
            "factor_regs",
            vec![
                ("OffsetW", p("OffsetW")),
                ("GainW", p("GainW")),
                ("TW", p("TW")),
                ("RW", p("RW")),
                ("DriftOW", p("DriftOW")),
                ("DriftAW", p("DriftAW")),
                ("RampFrac", p("RampFrac")),
                ("DetectW", p("DetectW")),
                ("InitG", p("InitG")),
                ("InitT", p("InitT")),
                ("InitR", p("InitR")),
            ],
        ),
        // extremes at 3-bit codes (ties everywhere), and at the ADC's width.
        v("extremes_small", "extremes", vec![("CodeW", 3)]),
        v("extremes_cfg", "extremes", vec![("CodeW", p("AdcBits"))]),
        // step_gate at 5-bit points, and at the configured width and step.
        v("step_gate_small", "step_gate", vec![("InW", 5), ("MinStep", 4)]),
        v("step_gate_cfg", "step_gate", vec![("InW", p("CompW")), ("MinStep", p("MinStep"))]),
        // noise_meter at 5-bit points and 8-bit r2 (a 16-bit sum), in both
        // forms (Split 0: the add at the sample's edge; 1: in the clock
        // after, the folded schedule's), and at the configured widths and
        // step in the folded form, the default top's.
        v(
            "noise_small",
            "noise_meter",
            vec![("InW", 5), ("Rad2W", 8), ("SumW", 16), ("CountW", 7), ("Step", 6), ("Split", 0)],
        ),
        v(
            "noise_small_split",
            "noise_meter",
            vec![("InW", 5), ("Rad2W", 8), ("SumW", 16), ("CountW", 7), ("Step", 6), ("Split", 1)],
        ),
        v(
            "noise_cfg",
            "noise_meter",
            vec![
                ("InW", p("CompW")),
                ("Rad2W", p("NoiseR2W")),
                ("SumW", p("NoiseSumW")),
                ("CountW", p("NoiseCountW")),
                ("Step", p("NoiseStep")),
                ("Split", 1),
            ],
        ),
        // anchor_ctl (the sector anchors' control both accumulators hold) at
        // 5-bit points, two slots a sector and every second LFSR state
        // replacing, and at the configured widths (the accumulators' first
        // three parameters).
        v("anchor_small", "anchor_ctl", acc_small[..3].to_vec()),
        v("anchor_cfg", "anchor_ctl", acc_cfg[..3].to_vec()),
        // accumulate_fold at small points on a narrow multiplier (every
        // wide operand split), and at the configured widths; accumulate (the
        // parallel schedule's: every term in the sample's clock) at the same.
        // (accumulate_fold has no den widths: its sums are words of SumW bits.)
        v("acc_fold_small", "accumulate_fold", [no_den(&acc_small), vec![("MulW", 7)]].concat()),
        v("acc_fold_cfg", "accumulate_fold", [no_den(&acc_cfg), vec![("MulW", p("FoldMulW"))]].concat()),
        v("acc_par_small", "accumulate", acc_small),
        v("acc_par_cfg", "accumulate", acc_cfg),
        cordic(h, "cordic_comb", 0, 1, p("CordicIter")),
        cordic(h, "cordic_fold", 1, 1, p("CordicPerClock")),
        cordic(h, "cordic_fold3", 1, 1, 3),
        cordic(h, "cordic_pipe", 0, 5, (p("CordicIter") + 4) / 5),
        // the solver FSM (the parallel schedule's) at the configured widths.
        solver(h, rtl, "solver_par"),
        // The machine's divider at two-limb registers and a byte of quotient,
        // and at the default program's register sizes.
        v("ucode_div_small", "ucode_div", vec![("XW", 32), ("YW", 32), ("QW", 8), ("SW", 8)]),
        v(
            "ucode_div_cfg",
            "ucode_div",
            vec![("XW", 16 * p("UcodeXL")), ("YW", 16 * p("UcodeYL")), ("QW", p("UcodeQW")), ("SW", 8)],
        ),
        // The solver machine with the default configuration's program (the
        // header's ROM literal and register sizes).
        Variant {
            name: "ucode_cpu_cfg",
            module: "ucode_cpu",
            params: vec![
                ("Depth", p("UcodeDepth")),
                ("PcW", p("UcodePcW")),
                ("XL", p("UcodeXL")),
                ("YL", p("UcodeYL")),
                ("QW", p("UcodeQW")),
                ("SqrtW", p("SqrtW")),
            ],
            literals: vec![("Rom", rom_literal(header))],
        },
    ]
}

/// The header's ROM literal (`UcodeRom`).
fn rom_literal(header: &str) -> String {
    header
        .lines()
        .find_map(|l| l.strip_prefix("localparam [UcodeDepth*48-1:0] UcodeRom = "))
        .and_then(|v| v.strip_suffix(';'))
        .unwrap_or_else(|| fail("header: no UcodeRom"))
        .to_string()
}

/// The solver at the default configuration's widths: every integer
/// parameter of its declaration from the header; the alpha-beta table from
/// the model (`control::drift::ab_shifts`), packed as the top packs it.
fn solver(h: &BTreeMap<String, i64>, rtl: &Path, name: &'static str) -> Variant {
    let file = rtl.join("solver.v");
    let src = std::fs::read_to_string(&file).unwrap_or_else(|e| fail(&format!("{}: {e}", file.display())));
    let decl = src.split("module solver").nth(1).and_then(|m| m.split(") (").next()).unwrap_or("");
    let mut params = vec![];
    for item in decl.split("parameter integer ").skip(1) {
        let n = item.split(|c: char| !(c.is_alphanumeric() || c == '_')).next().unwrap_or("");
        let v = *h.get(n).unwrap_or_else(|| fail(&format!("header: no localparam {n} (solver)")));
        params.push((&*Box::leak(n.to_string().into_boxed_str()), v));
    }
    let max_k = amrcomp_model::control::drift::MAX_K;
    // Entry k at bits [k*10 +: 10], k = 1..=MAX_K + 1 (0 at k = 0): {a, b}.
    let mut bits = String::new();
    for k in (0..=max_k + 1).rev() {
        let (a, b) = if k == 0 { (0, 0) } else { amrcomp_model::control::drift::ab_shifts(k) };
        let _ = write!(bits, "{a:05b}{b:05b}");
    }
    Variant { name, module: "solver", params, literals: vec![("AbTable", format!("{}'b{bits}", (max_k + 2) * 10))] }
}

/// A sequencer with the header's status word and bit positions.
fn seq(h: &BTreeMap<String, i64>, name: &'static str, pos_w: i64, len: i64, max_ticks: i64, coarse: i64) -> Variant {
    let p = |n: &str| *h.get(n).unwrap_or_else(|| fail(&format!("header: no localparam {n}")));
    let mut params = vec![
        ("PosW", pos_w),
        ("WindowLen", len),
        ("MaxWindowTicks", max_ticks),
        ("StatusW", p("StatusW")),
        ("Coarse", coarse),
    ];
    for (param, bit) in [
        ("BitConverged", "StatusBitConverged"),
        ("BitUpdated", "StatusBitUpdated"),
        ("BitHold", "StatusBitHold"),
        ("BitNoCoverage", "StatusBitNoCoverage"),
        ("BitSingular", "StatusBitSingular"),
        ("BitInitial", "StatusBitInitial"),
        ("BitAcquiring", "StatusBitAcquiring"),
        ("BitCoarse", "StatusBitCoarse"),
    ] {
        params.push((param, p(bit)));
    }
    Variant { name, module: "sequencer", params, literals: vec![] }
}

/// The default configuration's CORDIC in one schedule: its atan table from
/// the model (`fxp::cordic::CordicTable`), packed as the top packs it.
fn cordic(h: &BTreeMap<String, i64>, name: &'static str, folded: i64, stages: i64, per_clock: i64) -> Variant {
    let p = |n: &str| *h.get(n).unwrap_or_else(|| fail(&format!("header: no localparam {n}")));
    let (iter, angle, guard, zw) = (p("CordicIter"), p("AngleW"), p("CordicGuard"), p("CordicZW"));
    let t = amrcomp_model::fxp::cordic::CordicTable::new(iter as u32, angle as u32, guard as u32);
    // Entry i at bits [i*ZW +: ZW]: binary digits, most significant first.
    let mut bits = String::new();
    for a in t.atan.iter().rev() {
        let _ = write!(bits, "{:0w$b}", *a as u64 & ((1u64 << zw) - 1), w = zw as usize);
    }
    Variant {
        name,
        module: "cordic",
        params: vec![
            ("InW", p("CompW")),
            ("XyW", p("CordicW")),
            ("ZW", zw),
            ("AngleW", angle),
            ("Guard", guard),
            ("Iter", iter),
            ("Folded", folded),
            ("PerClock", per_clock),
            ("Stages", stages),
        ],
        literals: vec![("Atan", format!("{}'b{bits}", iter * zw))],
    }
}

/// The port names of `module` in `src`, in declaration order (ANSI port
/// list; comments dropped; the last identifier of each comma item).
fn ports(src: &str, module: &str) -> Vec<String> {
    let text: String = src.lines().map(|l| l.split("//").next().unwrap_or("")).collect::<Vec<_>>().join("\n");
    let start = text.find(&format!("module {module}")).unwrap_or_else(|| fail(&format!("no module {module}")));
    let body = &text[start..];
    // The port list: after the parameter list's ") (", or right after the
    // name for a module without parameters, up to the first ");".
    let name_end = format!("module {module}").len();
    let after = &body[name_end..];
    let open = if after.trim_start().starts_with('(') {
        name_end + (after.len() - after.trim_start().len()) + 1
    } else {
        body.find(") (").unwrap_or_else(|| fail(&format!("{module}: no port list"))) + 3
    };
    let close = open + body[open..].find(");").unwrap_or_else(|| fail(&format!("{module}: port list not closed")));
    body[open..close]
        .split(',')
        .filter_map(|item| {
            item.split(|c: char| !(c.is_alphanumeric() || c == '_')).rfind(|w| !w.is_empty()).map(String::from)
        })
        .collect()
}

/// Mutants of single modules to build in place of variants (the block
/// stage of `scripts/mutants --rtl`): `AMRCOMP_BLOCK_MUTANTS` holds
/// `variant=path` pairs separated by `;`, each path a Verilog file with the
/// mutated module under its own name and its parameters bound (Yosys's
/// `write_verilog` of the elaborated, mutated module and its submodules).
fn mutants() -> BTreeMap<String, std::path::PathBuf> {
    println!("cargo:rerun-if-env-changed=AMRCOMP_BLOCK_MUTANTS");
    let spec = std::env::var("AMRCOMP_BLOCK_MUTANTS").unwrap_or_default();
    let mut m = BTreeMap::new();
    for item in spec.split(';').filter(|s| !s.is_empty()) {
        let (name, path) = item
            .split_once('=')
            .unwrap_or_else(|| fail(&format!("AMRCOMP_BLOCK_MUTANTS: `{item}` is not variant=path")));
        println!("cargo:rerun-if-changed={path}");
        m.insert(name.to_string(), std::path::PathBuf::from(path));
    }
    m
}

/// Where the blocks are built from and into.
pub struct Ctx<'a> {
    pub rtl: &'a Path,
    pub csrc: &'a Path,
    pub out: &'a Path,
    pub verilator: &'a str,
    pub vinc: &'a Path,
}

/// Verilates and compiles every block variant (through `cache`, keyed by
/// `inputs` and the variant's parameters and shim), returning the bindings.
pub fn build<'a>(ctx: &Ctx<'a>, cache: &mut super::cache::Cache<'a>, inputs: &[&[u8]], header: &str) -> String {
    let Ctx { rtl, csrc, out, verilator, vinc } = *ctx;
    let h = header_params(header);
    let mutants = mutants();
    let mut bindings =
        String::from("/// The block variants this crate was built with.\npub static BLOCKS: &[BlockVt] = &[\n");
    let mut externs = String::new();
    for v in variants(&h, rtl, header) {
        let file = rtl.join(format!("{}.v", v.module));
        let src = std::fs::read_to_string(&file).unwrap_or_else(|e| fail(&format!("{}: {e}", file.display())));
        let names = ports(&src, v.module);
        let prefix = format!("Vblk_{}", v.name);
        let mut shim = format!(
            "#include <cstdint>\n#include \"verilated.h\"\n#include \"{prefix}.h\"\n#include \"block_ports.h\"\n\
             struct S {{ VerilatedContext ctx; {prefix}* top; }};\nextern \"C\" {{\n\
             void* blk_{n}_new() {{ S* s = new S; s->top = new {prefix}(&s->ctx, \"top\"); s->top->eval(); return s; }}\n\
             void blk_{n}_free(void* p) {{ S* s = (S*)p; s->top->final(); delete s->top; delete s; }}\n\
             void blk_{n}_eval(void* p) {{ ((S*)p)->top->eval(); }}\n",
            n = v.name
        );
        let _ = writeln!(
            shim,
            "int blk_{}_set(void* p, int i, const uint32_t* w) {{\n  auto* t = ((S*)p)->top;\n  switch (i) {{",
            v.name
        );
        for (i, name) in names.iter().enumerate() {
            let _ = writeln!(shim, "    case {i}: put(t->{name}, w); return 0;");
        }
        let _ = writeln!(shim, "  }}\n  return -1;\n}}");
        let _ = writeln!(
            shim,
            "int blk_{}_get(void* p, int i, uint32_t* w) {{\n  auto* t = ((S*)p)->top;\n  switch (i) {{",
            v.name
        );
        for (i, name) in names.iter().enumerate() {
            let _ = writeln!(shim, "    case {i}: take(t->{name}, w); return 0;");
        }
        let _ = writeln!(shim, "  }}\n  return -1;\n}}\n}}");
        let lib = format!("amrcomp_blk_{}", v.name);
        let key = format!("{:?} {:?} {:?}", v.module, v.params, v.literals);
        let mut all: Vec<&[u8]> = inputs.to_vec();
        all.extend([key.as_bytes(), shim.as_bytes()]);
        let mutant = mutants.get(v.name).map(|p| (p, super::cache::read_all(std::slice::from_ref(p))));
        if let Some((_, text)) = &mutant {
            all.push(text);
        }
        let (name, module, params, literals) = (v.name, v.module, v.params.clone(), v.literals.clone());
        let mutant_path = mutant.as_ref().map(|(p, _)| p.to_path_buf());
        let (prefix2, shim) = (prefix.clone(), shim.clone());
        cache.link(&lib.clone(), &all, move || {
            let (v, prefix, mutant) =
                (Variant { name, module, params, literals }, prefix2, mutant_path.map(|p| (p, ())));
            let dir = out.join("blocks").join(v.name);
            if dir.exists() {
                std::fs::remove_dir_all(&dir).unwrap_or_else(|e| fail(&format!("{}: {e}", dir.display())));
            }
            std::fs::create_dir_all(&dir).unwrap_or_else(|e| fail(&format!("{}: {e}", dir.display())));
            // A module's own submodules (gain_mul uses round_sat_shr): every file is given.
            let mut cmd = Command::new(verilator);
            cmd.args(["--cc", "-O3", "-Wno-fatal", "--top-module", v.module, "--prefix", &prefix, "--Mdir"]).arg(&dir);
            if let Some((path, _)) = &mutant {
                // A mutant: the module with its parameters bound, alone.
                cmd.arg(path);
            } else {
                for (k, val) in &v.params {
                    cmd.arg(format!("-G{k}={val}"));
                }
                for (k, val) in &v.literals {
                    cmd.arg(format!("-G{k}={val}"));
                }
                cmd.args(
                    files_with_ext(rtl, "v").into_iter().filter(|p| p.file_stem().is_some_and(|s| s != "amrcomp_top")),
                );
            }
            let st = cmd.status().unwrap_or_else(|e| fail(&format!("running verilator: {e}")));
            if !st.success() {
                fail(&format!("verilator failed on block {}", v.name));
            }
            let shim_path = dir.join("shim.cpp");
            std::fs::write(&shim_path, &shim).unwrap_or_else(|e| fail(&format!("{}: {e}", shim_path.display())));
            let cpps = files_with_ext(&dir, "cpp");
            let mut b = cc::Build::new();
            b.cpp(true).std("c++17").warnings(false).include(vinc).include(vinc.join("vltstd")).include(&dir);
            b.include(csrc).flag_if_supported("-faligned-new");
            super::unity::compile(&b, &dir, &cpps, 1, &lib);
        });
        let _ = writeln!(
            externs,
            "extern \"C\" {{\n    fn blk_{n}_new() -> *mut c_void;\n    fn blk_{n}_free(s: *mut c_void);\n    \
             fn blk_{n}_eval(s: *mut c_void);\n    fn blk_{n}_set(s: *mut c_void, i: c_int, w: *const u32) -> c_int;\n    \
             fn blk_{n}_get(s: *mut c_void, i: c_int, w: *mut u32) -> c_int;\n}}",
            n = v.name
        );
        let params: Vec<String> = v.params.iter().map(|(k, val)| format!("({k:?}, {val})")).collect();
        let _ = writeln!(
            bindings,
            "    BlockVt {{ name: {n:?}, module: {m:?}, params: &[{p}], ports: &{ports:?}, new: blk_{n}_new, \
             free: blk_{n}_free, eval: blk_{n}_eval, set: blk_{n}_set, get: blk_{n}_get }},",
            n = v.name,
            m = v.module,
            p = params.join(", "),
            ports = names
        );
    }
    bindings.push_str("];\n");
    if let Some(n) = mutants.keys().find(|n| !bindings.contains(&format!("name: {n:?},"))) {
        fail(&format!("AMRCOMP_BLOCK_MUTANTS: no block variant {n}"));
    }
    externs + &bindings
}
