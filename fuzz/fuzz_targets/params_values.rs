//! Parameter files that are valid JSON with every field in place, so the fuzzer spends its
//! time on validation and the short runs rather than on the JSON parser: each input is a list
//! of edits (field, how, value) applied to the default file. Same checks as `params`.
//!
//! With `H4_FUZZ_DUMP_DIR` set, each file is also written there, so the interesting ones can
//! join `corpus/params` as plain JSON (see README.md).
#![no_main]

use std::sync::OnceLock;

use h4_core::Params;
use h4_fuzz::params_input::{params_text, KnownBugs};
use libfuzzer_sys::fuzz_target;
use serde_json::Value;

/// Values at the edges: zero, ±1, huge, tiny, subnormal.
const EDGES: [f64; 12] = [
    0.0,
    -0.0,
    1.0,
    -1.0,
    1e308,
    f64::MAX,
    1e154,
    1e-300,
    f64::MIN_POSITIVE,
    5e-324,
    1e6,
    1e-9,
];

/// The default file and the JSON pointer of each of its numbers.
fn default_file() -> &'static (Value, Vec<String>) {
    static FILE: OnceLock<(Value, Vec<String>)> = OnceLock::new();
    FILE.get_or_init(|| {
        fn walk(v: &Value, at: String, out: &mut Vec<String>) {
            match v {
                Value::Object(m) => m
                    .iter()
                    .for_each(|(k, v)| walk(v, format!("{at}/{k}"), out)),
                Value::Array(a) => a
                    .iter()
                    .enumerate()
                    .for_each(|(i, v)| walk(v, format!("{at}/{i}"), out)),
                _ => out.push(at),
            }
        }
        let value = serde_json::to_value(Params::default()).unwrap_or_default();
        let mut pointers = Vec::new();
        walk(&value, String::new(), &mut pointers);
        (value, pointers)
    })
}

fuzz_target!(|edits: Vec<(u8, u8, f64)>| {
    let (default, pointers) = default_file();
    let mut file = default.clone();
    for (field, how, x) in edits {
        let pointer = &pointers[usize::from(field) % pointers.len()];
        let Some(slot) = file.pointer_mut(pointer) else {
            continue;
        };
        let d = slot.as_f64().unwrap_or(0.0);
        let v = match how % 4 {
            0 => x,
            1 => d * (1.0 + x.tanh()),
            2 => EDGES[(x.to_bits() % EDGES.len() as u64) as usize],
            _ => -d,
        };
        // Non-finite values become null: refused as JSON, like a hand-written NaN.
        *slot = serde_json::json!(v);
    }
    let text = file.to_string();
    if let Some(dir) = std::env::var_os("H4_FUZZ_DUMP_DIR") {
        let name = format!("{:016x}.json", fnv1a(text.as_bytes()));
        let _ = std::fs::write(std::path::Path::new(&dir).join(name), &text);
    }
    if let Err(e) = params_text(&text, h4_fuzz::RUN_S, KnownBugs::from_env()) {
        panic!("{e}\ninput: {text}");
    }
});

fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3)
    })
}
