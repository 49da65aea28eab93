//! Fuzzes the CSV log reader: any input gives a log or an error naming row and column.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use upright_robots::csv_log::{AccelUnits, CsvLog, GyroUnits};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(log) = CsvLog::parse(text, Path::new("fuzz.csv"), AccelUnits::G, GyroUnits::DegreesPerSecond) {
        assert!(!log.samples.is_empty());
        assert!(log.samples.windows(2).all(|w| w[1].t > w[0].t));
    }
});
