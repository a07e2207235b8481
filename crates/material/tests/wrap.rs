//! `Wrap::apply` against its documented rules, for sizes with and without the power-of-two
//! shortcut and coordinates inside, below and far beyond the level.

use material::texture::Wrap;

#[test]
fn wrap_follows_its_rules_for_every_size() {
    for size in 1u32..=17 {
        let n = size as i64;
        for i in (-5 * n - 3)..(5 * n + 3) {
            let m = i.rem_euclid(2 * n);
            let mirrored = if m < n { m } else { 2 * n - 1 - m };
            assert_eq!(Wrap::Repeat.apply(i, size) as i64, i.rem_euclid(n), "repeat {i} in {size}");
            assert_eq!(Wrap::ClampToEdge.apply(i, size) as i64, i.clamp(0, n - 1), "clamp {i} in {size}");
            assert_eq!(Wrap::MirroredRepeat.apply(i, size) as i64, mirrored, "mirror {i} in {size}");
        }
    }
    // Hand-picked: a 4-texel level.
    assert_eq!([-5, -1, 4, 9].map(|i| Wrap::Repeat.apply(i, 4)), [3, 3, 0, 1]);
    assert_eq!([-5, -1, 4, 9].map(|i| Wrap::MirroredRepeat.apply(i, 4)), [3, 0, 3, 1]);
    assert_eq!([i64::MIN, i64::MAX].map(|i| Wrap::ClampToEdge.apply(i, 4)), [0, 3]);
    assert_eq!([i64::MIN, i64::MAX].map(|i| Wrap::Repeat.apply(i, 4)), [0, 3]);
}
