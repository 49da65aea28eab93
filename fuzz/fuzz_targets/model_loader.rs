//! Fuzzes the attitude-model file loader: any input gives a model or an error.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;
use upright_plugins::AttitudeModel;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(m) = AttitudeModel::from_ron_str(text, Path::new("fuzz_model.ron"), None) {
        // A model that loads must evaluate to finite values everywhere.
        let sm = m.at_speed([0.1, -0.2, 0.3]);
        for k in 0..16 {
            let theta = -std::f64::consts::PI + k as f64 * 0.4;
            for ms in sm.eval(theta) {
                assert!(ms.mean.is_finite() && ms.std.is_finite());
            }
        }
    }
});
