//! The scenario-link decoder on any bytes: refused, or settings in range that survive their
//! own encoding (`tests/link_input/mod.rs`).
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Err(e) = h4_fuzz::link_input::link(&text) {
        panic!("{e}");
    }
});
