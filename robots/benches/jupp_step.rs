//! Placeholder so the manifest parses; the robot engineer replaces it with the criterion benchmark.
fn main() {}
