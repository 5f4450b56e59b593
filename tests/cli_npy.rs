//! NumPy `.npy` traces (issue 12, item 2; docs/io.md, "NumPy traces"): in
//! and out of `run` and `simulate`, chosen by the extension; every dtype
//! and shape read gives the same run as the CSV of the same columns; every
//! malformed file is refused naming the file and the fault, exit 2, no
//! panic.

use std::os::unix::fs::FileTypeExt;
use std::path::{Path, PathBuf};
use std::process::Output;

mod common;
use common::{amrcomp, refused, stderr, write};

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// A `.npy` file as NumPy writes it (version 1.0), with any dict text.
fn npy_raw(path: &Path, dict: &str, data: &[u8]) {
    let mut text = dict.as_bytes().to_vec();
    while (10 + text.len() + 1) % 64 != 0 {
        text.push(b' ');
    }
    text.push(b'\n');
    let mut b = b"\x93NUMPY\x01\x00".to_vec();
    b.extend_from_slice(&(text.len() as u16).to_le_bytes());
    b.extend_from_slice(&text);
    b.extend_from_slice(data);
    std::fs::write(path, b).unwrap();
}

fn npy(path: &Path, descr: &str, shape: &str, data: &[u8]) {
    npy_raw(path, &format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape}, }}"), data);
}

fn f64_bytes(rows: &[Vec<f64>], big_endian: bool) -> Vec<u8> {
    rows.iter().flatten().flat_map(|v| if big_endian { v.to_be_bytes() } else { v.to_le_bytes() }).collect()
}

/// The simulated trace's seven columns, parsed from its CSV.
fn csv_rows(path: &Path) -> Vec<Vec<f64>> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').map(|f| f.parse().unwrap()).collect())
        .collect()
}

fn csv_of(path: &Path, header: &str, rows: &[Vec<f64>]) {
    let mut t = format!("{header}\n");
    for r in rows {
        t.push_str(&r.iter().map(f64::to_string).collect::<Vec<_>>().join(","));
        t.push('\n');
    }
    std::fs::write(path, t).unwrap();
}

fn ok(o: &Output) -> String {
    assert!(o.status.success(), "{}", stderr(o));
    String::from_utf8(o.stdout.clone()).unwrap()
}

/// A short simulated trace, as CSV and as `.npy`.
fn simulated(dir: &Path) -> (PathBuf, PathBuf) {
    let (c, n) = (dir.join("t.csv"), dir.join("t.npy"));
    let args = ["simulate", "--paper-case", "5", "--speed-hz", "500", "--duration-s", "0.03", "--noise-rms", "1e-5"];
    ok(&amrcomp(&[&args[..], &["--out", s(&c)]].concat()));
    ok(&amrcomp(&[&args[..], &["--out", s(&n)]].concat()));
    (c, n)
}

/// Reads a float64 (N, cols) `.npy` file back with npyz.
fn read_npy(path: &Path) -> (Vec<u64>, Vec<f64>) {
    let f = npyz::NpyFile::new(std::fs::File::open(path).unwrap()).unwrap();
    let shape = f.shape().to_vec();
    (shape, f.into_vec::<f64>().unwrap())
}

#[test]
fn simulate_npy_holds_the_csv_columns_and_runs_the_same() {
    let dir = tempfile::tempdir().unwrap();
    let (c, n) = simulated(dir.path());
    let rows = csv_rows(&c);
    let (shape, data) = read_npy(&n);
    assert_eq!(shape, [rows.len() as u64, 7]);
    let flat: Vec<u64> = rows.iter().flatten().map(|v| v.to_bits()).collect();
    assert_eq!(data.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), flat);
    for engine in ["float", "fixed"] {
        for extra in [&[][..], &["--json"][..]] {
            let a = ok(&amrcomp(&[&["run", "--engine", engine, "--input", s(&c)][..], extra].concat()));
            let b = ok(&amrcomp(&[&["run", "--engine", engine, "--input", s(&n)][..], extra].concat()));
            assert_eq!(a, b, "{engine} {extra:?}");
        }
    }
}

#[test]
fn run_out_npy_holds_the_csv_output() {
    let dir = tempfile::tempdir().unwrap();
    let (c, n) = simulated(dir.path());
    for engine in ["float", "fixed"] {
        let oc = dir.path().join("o.csv");
        ok(&amrcomp(&["run", "--engine", engine, "--input", s(&c), "--out", s(&oc)]));
        let want: Vec<u64> = csv_rows(&oc).iter().flatten().map(|v| v.to_bits()).collect();
        // From a CSV (the count written at the end) and from a .npy (known at the start).
        for input in [&c, &n] {
            let on = dir.path().join("o.npy");
            ok(&amrcomp(&["run", "--engine", engine, "--input", s(input), "--out", s(&on)]));
            let (shape, data) = read_npy(&on);
            assert_eq!(shape, [want.len() as u64 / 4, 4], "{engine} {}", input.display());
            assert_eq!(data.iter().map(|v| v.to_bits()).collect::<Vec<_>>(), want, "{engine}");
        }
    }
}

#[test]
fn every_dtype_and_shape_runs_as_the_csv_of_its_columns() {
    let dir = tempfile::tempdir().unwrap();
    let (c, _) = simulated(dir.path());
    let rows = csv_rows(&c);
    let cols = |k: usize| rows.iter().map(|r| r[..k].to_vec()).collect::<Vec<_>>();
    let n = rows.len();
    let names = ["vout1,vout2", "vout1,vout2,theta_deg"];
    for (k, header) in [(2, names[0]), (3, names[1])] {
        let (pc, pn, pb) = (dir.path().join("c.csv"), dir.path().join("c.npy"), dir.path().join("b.npy"));
        csv_of(&pc, header, &cols(k));
        npy(&pn, "<f8", &format!("({n}, {k})"), &f64_bytes(&cols(k), false));
        npy(&pb, ">f8", &format!("({n}, {k})"), &f64_bytes(&cols(k), true));
        for engine in ["float", "fixed"] {
            let want = ok(&amrcomp(&["run", "--json", "--engine", engine, "--input", s(&pc)]));
            assert_eq!(ok(&amrcomp(&["run", "--json", "--engine", engine, "--input", s(&pn)])), want, "{k} {engine}");
            assert_eq!(ok(&amrcomp(&["run", "--json", "--engine", engine, "--input", s(&pb)])), want, "{k} big-endian");
        }
    }
    // int16 codes of the engines' default ADC (±0.1 V, 16 bits) against the CSV of their volts.
    let adc = amrcomp_model::fxp::PipelineConfig::default().adc();
    let codes: Vec<[i16; 2]> = rows.iter().map(|r| [adc.code(r[0]) as i16, adc.code(r[1]) as i16]).collect();
    let volts: Vec<Vec<f64>> = codes.iter().map(|c| c.iter().map(|&x| adc.volts(i64::from(x))).collect()).collect();
    let (pc, pn) = (dir.path().join("v.csv"), dir.path().join("codes.npy"));
    csv_of(&pc, names[0], &volts);
    npy(&pn, "<i2", &format!("({n}, 2)"), &codes.iter().flatten().flat_map(|c| c.to_le_bytes()).collect::<Vec<_>>());
    for engine in ["float", "fixed"] {
        let want = ok(&amrcomp(&["run", "--json", "--engine", engine, "--input", s(&pc)]));
        assert_eq!(ok(&amrcomp(&["run", "--json", "--engine", engine, "--input", s(&pn)])), want, "codes {engine}");
    }
}

#[test]
fn malformed_files_are_refused_naming_the_fault() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("bad.npy");
    let two = f64_bytes(&[vec![0.01, 0.02], vec![0.02, 0.01]], false);
    let run = || amrcomp(&["run", "--input", s(&p)]);
    npy(&p, "<f4", "(2, 2)", &[0; 16]);
    refused(&run(), &["bad.npy", "dtype `<f4`", "expected int16"]);
    npy(&p, "<i4", "(2, 2)", &[0; 32]);
    refused(&run(), &["bad.npy", "dtype `<i4`"]);
    npy(&p, "<f8", "(2, 5)", &[0; 80]);
    refused(&run(), &["bad.npy", "shape (2, 5)"]);
    npy(&p, "<f8", "(4,)", &[0; 32]);
    refused(&run(), &["bad.npy", "shape (4)"]);
    npy(&p, "<i2", "(2, 3)", &[0; 12]);
    refused(&run(), &["bad.npy", "`<i2`, shape (2, 3)"]);
    npy_raw(&p, "{'descr': '<f8', 'fortran_order': True, 'shape': (2, 2), }", &two);
    refused(&run(), &["bad.npy", "Fortran", "C order"]);
    npy(&p, "<f8", "(3, 2)", &two[..28]);
    refused(&run(), &["bad.npy", "truncated", "declares 3 samples", "ends after 1 and 12 bytes"]);
    npy(&p, "<f8", "(1, 2)", &two);
    refused(&run(), &["bad.npy", "data after the 1 samples"]);
    npy(&p, "<f8", "(0, 2)", &[]);
    refused(&run(), &["bad.npy", "no samples"]);
    npy(&p, "<f8", "(2, 2)", &f64_bytes(&[vec![0.01, 0.02], vec![0.02, f64::NAN]], false));
    refused(&run(), &["bad.npy", "sample 1", "`vout2`", "NaN is not a finite number"]);
    npy_raw(&p, "{'descr': [('a', '<f8'), ('b', '<f8')], 'fortran_order': False, 'shape': (2,), }", &two);
    refused(&run(), &["bad.npy", "structured"]);
    write(dir.path(), "bad.npy", "vout1,vout2\n0.01,0.02\n");
    refused(&run(), &["bad.npy", "not a readable NumPy .npy file"]);
    std::fs::write(&p, b"\x93NUMPY\x01\x00\x76").unwrap();
    refused(&run(), &["bad.npy", "ends inside the header"]);
    npy_raw(&p, "{'descr': '<f8', 'fortran_order': False, 'shape': (2, 2) ", &two);
    refused(&run(), &["bad.npy", "not a readable NumPy .npy file"]);
    // golden reads traces the same way.
    npy(&p, "<f8", "(3, 2)", &two);
    let v = dir.path().join("v");
    refused(&amrcomp(&["golden", "--input", s(&p), "--out", s(&v)]), &["bad.npy", "truncated"]);
}

fn mkfifo(p: &Path) {
    let c = std::ffi::CString::new(p.as_os_str().as_encoded_bytes()).unwrap();
    // SAFETY: a valid C string; mkfifo only creates the node.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0, "mkfifo {}", p.display());
}

#[test]
fn npy_to_a_fifo_needs_the_count_in_advance() {
    let dir = tempfile::tempdir().unwrap();
    let (c, n) = simulated(dir.path());
    let fifo = dir.path().join("o.npy");
    mkfifo(&fifo);
    // From a CSV the count is known only at the end, and a FIFO cannot be rewound.
    refused(&amrcomp(&["run", "--input", s(&c), "--out", s(&fifo)]), &["o.npy", "sample count in advance"]);
    // From a .npy it is known at the start.
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read(fifo).unwrap())
    };
    ok(&amrcomp(&["run", "--input", s(&n), "--out", s(&fifo)]));
    let got = reader.join().unwrap();
    let file = dir.path().join("f.npy");
    ok(&amrcomp(&["run", "--input", s(&n), "--out", s(&file)]));
    assert_eq!(got, std::fs::read(&file).unwrap());
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
}
