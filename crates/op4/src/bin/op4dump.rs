//! `op4dump FILE`: every matrix of an OUTPUT4 file as JSON on stdout, each value's IEEE bits
//! in hexadecimal (so that a caller compares bit for bit, e.g. the Python tests against
//! pyNastran); the reader's error on stderr with exit code 1.

use op4::{Data, Encoding, Op4, Precision, Storage};

fn json_str(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 => o.push_str(&format!("\\u{:04x}", c as u32)),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

fn main() {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: op4dump FILE.op4");
        std::process::exit(2);
    };
    let file = match Op4::read(&path) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(1);
        }
    };
    let encoding = match file.encoding {
        Encoding::Ascii => "ascii",
        Encoding::Binary { big_endian: true } => "binary-big",
        Encoding::Binary { big_endian: false } => "binary-little",
    };
    let mut out = format!("{{\"encoding\":\"{encoding}\",\"matrices\":[");
    for (i, m) in file.matrices.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        let storage = match m.storage {
            Storage::Dense => "dense",
            Storage::Sparse => "sparse",
            Storage::BigMat => "bigmat",
        };
        let precision = match m.precision {
            Precision::Single => "single",
            Precision::Double => "double",
        };
        // Complex values as re, im pairs in column-major order.
        let bits: Vec<String> = match &m.data {
            Data::Real(v) => v
                .iter()
                .map(|x| format!("\"{:016x}\"", x.to_bits()))
                .collect(),
            Data::Complex(v) => v
                .iter()
                .flat_map(|z| [z.re, z.im])
                .map(|x| format!("\"{:016x}\"", x.to_bits()))
                .collect(),
        };
        out += &format!(
            "{{\"name\":{},\"nrows\":{},\"ncols\":{},\"form\":{},\"type\":{},\"precision\":\"{precision}\",\"storage\":\"{storage}\",\"bits\":[{}]}}",
            json_str(&m.name),
            m.nrows,
            m.ncols,
            m.form,
            m.type_code(),
            bits.join(",")
        );
    }
    out += "]}";
    println!("{out}");
}
