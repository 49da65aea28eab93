//! Fuzzes the scenario parser and every non-robot plugin's config parser: any input
//! must give a scenario or a located error, never a panic.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use upright_core::{BuildContext, PluginKind, Registry, Scenario};
use upright_plugins as _;
use upright_robots as _;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let Ok(s) = Scenario::from_str_at(text, Path::new("fuzz.ron")) else { return };
    let Ok(reg) = Registry::global() else { return };
    let ctx = BuildContext { seed: 0, control_dt: s.control_dt, physics_dt: s.physics_dt, base_dir: Path::new(".") };
    for (kind, specs) in [
        (PluginKind::Sensor, &s.sensors),
        (PluginKind::Indicator, &s.indicators),
        (PluginKind::Reflex, &s.reflexes),
    ] {
        for spec in specs {
            let _ = s.build_plugin(reg, kind, spec, &ctx);
        }
    }
});
