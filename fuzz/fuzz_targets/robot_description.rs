//! Fuzzes the robot description parsers: any input text is parsed both as a Jupp RON
//! description (`JuppDescription::parse`) and as a URDF (`parse_urdf`); each must give
//! a value or an error, never a panic. What parses must then build the simulated Jupp
//! (`JuppRobot::new`, default options: the rapier world included) or fail cleanly, and a
//! robot that builds must step five control ticks of walking forward while turning, as
//! `tests/fuzz_parsers.rs` does: a description that parses is built on the shipped URDF,
//! a URDF that parses on the shipped description. A panic is a failure; an error is fine.
//!
//! No input selects what it is: both parsers are cheap, and a text is (almost) never
//! both a valid RON description and a valid URDF, so at most one robot is built per
//! input, and only for an input that parses. Input that is not UTF-8 is skipped.
#![no_main]

use libfuzzer_sys::fuzz_target;
use upright_core::{MotionCommand, Robot};
use upright_robots::jupp_description::{JUPP_RON, JUPP_URDF, parse_urdf};
use upright_robots::{JuppDescription, JuppOptions, JuppRobot};

/// A few control ticks of walking forward, turning: what was built must also step.
fn walk_a_little(r: &mut JuppRobot) {
    let cmd = MotionCommand { target: [0.5, 0.0, 0.3], ..MotionCommand::default() };
    for _ in 0..5 {
        if r.step(&cmd).is_err() {
            break;
        }
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(desc) = JuppDescription::parse(text, "fuzz.ron")
        && let Ok(mut r) = JuppRobot::new(desc, JUPP_URDF, "jupp.urdf", JuppOptions::default())
    {
        walk_a_little(&mut r);
    }
    if parse_urdf(text, "fuzz.urdf").is_ok() {
        let desc = JuppDescription::parse(JUPP_RON, "jupp.ron").expect("the shipped description parses");
        if let Ok(mut r) = JuppRobot::new(desc, text, "fuzz.urdf", JuppOptions::default()) {
            walk_a_little(&mut r);
        }
    }
});
