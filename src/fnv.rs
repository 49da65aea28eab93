//! FNV-1a, 64 bit: the stable hash of an experiment's definition (its journal's
//! identity) and of the build (`build.rs` includes this file, so both hash alike).

/// The FNV-1a hash of `parts`, each followed by a separator byte 0xff, as 16 hex
/// digits.
pub fn fnv1a(parts: &[&[u8]]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for &b in *p {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        h ^= 0xff;
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}
