//! `Params::from_json` on any bytes: refused, or parameters that make a robot with a finite
//! home and short runs that are finite or stop with a typed error (h4-core's
//! `tests/input/mod.rs`). Known bugs are skipped unless `H4_CHECK_KNOWN_BUGS` is set.
#![no_main]

use h4_fuzz::params_input::{params_text, KnownBugs};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Err(e) = params_text(&text, h4_fuzz::RUN_S, KnownBugs::from_env()) {
        panic!("{e}\ninput: {text:?}");
    }
});
