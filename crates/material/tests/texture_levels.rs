//! `Texture::from_levels`: explicit mip chains are taken as given, and malformed ones are
//! refused with the level at fault.

use material::texture::{ColorSpace, Level, Texture, TextureError};

fn level(w: u32, h: u32, v: u8) -> Level {
    Level { width: w, height: h, rgba8: vec![v; (4 * w * h) as usize] }
}

#[test]
fn a_full_chain_is_kept_level_by_level() {
    let levels = vec![level(8, 3, 10), level(4, 1, 20), level(2, 1, 30), level(1, 1, 40)];
    let t = Texture::from_levels(levels.clone(), ColorSpace::Srgb).unwrap();
    assert_eq!(t.levels(), &levels[..]);
    assert_eq!((t.width(), t.height(), t.level_count()), (8, 3, 4));
    // The same image through from_rgba8 gets averaged levels instead (all 10s here).
    let made = Texture::from_rgba8(8, 3, vec![10; 96], ColorSpace::Srgb).unwrap();
    assert_ne!(made.levels()[1], levels[1]);
}

#[test]
fn a_level_that_is_not_the_halving_is_refused() {
    let e = Texture::from_levels(vec![level(4, 4, 0), level(2, 1, 0), level(1, 1, 0)], ColorSpace::Linear);
    assert_eq!(
        e,
        Err(TextureError::Level { level: 1, width: 2, height: 1, found: 8, expected_width: 2, expected_height: 2 })
    );
    let mut short = level(2, 2, 0);
    short.rgba8.pop();
    let e = Texture::from_levels(vec![level(4, 4, 0), short, level(1, 1, 0)], ColorSpace::Linear).unwrap_err();
    assert!(e.to_string().contains("mip level 1 is 2×2 texels with 15 bytes"), "{e}");
}

#[test]
fn missing_extra_or_no_levels_are_refused() {
    let e = Texture::from_levels(vec![level(4, 4, 0), level(2, 2, 0)], ColorSpace::Linear);
    assert!(matches!(e, Err(TextureError::LevelCount { expected: 3, found: 2, .. })), "{e:?}");
    let e = Texture::from_levels(vec![level(1, 1, 0), level(1, 1, 0)], ColorSpace::Linear);
    assert!(matches!(e, Err(TextureError::LevelCount { expected: 1, found: 2, .. })), "{e:?}");
    assert!(matches!(Texture::from_levels(vec![], ColorSpace::Linear), Err(TextureError::Size { .. })));
}
