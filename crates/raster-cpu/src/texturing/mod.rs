//! Texturing: what a draw's [`material::Textures`] ask of each stage, and the per-pixel work
//! (texture coordinates, level of detail, sampling, normal maps) of the fast and reference paths.
//!
//! # Conventions
//! - **Texture coordinates** are interpolated perspective-correctly: with the screen-space
//!   weights `w_k = E_k(x, y) / w_k^clip` of the triangle's vertices (`E_k` the edge functions),
//!   `Q = Σ w_k`, the barycentrics are `b_k = w_k / Q` and `uv = Σ b_k · uv_k` (in the
//!   difference form `uv_0 + b_1 (uv_1 − uv_0) + b_2 (uv_2 − uv_0)`). Each texture reads the
//!   set its [`material::texture::TextureRef::texcoord`] names ([`material::Mesh::uv`]); a mesh
//!   without that set reads uv (0, 0) everywhere. Clipped triangles carry the coordinates (and
//!   tangents) of their new vertices, interpolated in clip space.
//! - **Level of detail**: per pixel, from the analytic screen-space derivatives of the
//!   perspective-correct barycentrics, `∂b_k/∂x = (∂w_k/∂x − b_k · ∂Q/∂x) / Q` (and so for y;
//!   `∂w_k/∂x = a_k / w_k^clip` with `a_k` the edge function's x step), so that
//!   `∂uv/∂x = Σ ∂b_k/∂x · uv_k` exactly, in texture-coordinate units per pixel. The texture's
//!   transform ([`material::texture::UvTransform`]) maps the coordinates (`apply`) and its linear
//!   part the derivatives (`apply_vector`); then λ = [`material::texture::level_of_detail`] and
//!   [`material::texture::Sampler::sample`]. A GPU takes the same derivatives as finite
//!   differences over 2×2 pixel quads, which approximate these; the two backends agree within
//!   the parity tolerance.
//! - **Per-pixel (Phong) shading**: m_d is multiplied by the vertex colour and the base texel's
//!   rgb (the batch's `tint`), m_a by the same when `ambient_from_base` (`ambient_tint`: the
//!   vertex colour scales the base colour, which m_a follows),
//!   m_e by the emissive texel (`emissive_tint`). A normal map replaces N by
//!   `normalize(T·x·s + B·y·s + N·z)`, `(x, y, z) = 2·texel − 1`, with N the interpolated unit
//!   normal, T the interpolated [`material::Mesh::tangents`] transformed by the linear part of
//!   the model matrix (as the positions) and made orthogonal to N (Gram–Schmidt),
//!   B = sign(w) · sign(det M) · (N × T) (a mirroring transform turns the handedness over). A
//!   two-sided back face is lit with the mapped normal flipped (the surface seen from behind:
//!   T, B and N all turned over, as glTF viewers do). A mesh without
//!   tangents ignores its normal map (the scene crate generates tangents where a file has none);
//!   so does a tangent parallel to N.
//! - **Gouraud and flat shading** light vertices (faces) with the untextured material split in
//!   two ([`split_surfaces`]): the part the base texture scales (the diffuse term, and the
//!   ambient one when `ambient_from_base`, both with the vertex colour) and the rest (specular, and ambient otherwise), both
//!   without the emissive term. Both parts are interpolated (one pair per face when flat), and
//!   each pixel is `scaled · base.rgb + rest + m_e · emissive.rgb` (the emissive term only when
//!   the frame's terms include it). Normal maps are ignored there.
//! - **Alpha mask** (`alpha_cutoff`): in the depth resolve, a covered pixel nearer than the
//!   depth buffer is kept only when `base_alpha · base texel alpha` is not below the cutoff, so
//!   what lies behind a cut pixel shows. Without a base texture the draw is drawn whole or not
//!   at all (`base_alpha` alone). The mask's texture coordinates are computed in `f64` from the
//!   triangle's `f32` 1/w for both precisions, so that the fast path and the reference see the
//!   same visibility.
//! - A draw without textures ([`material::Textures::is_empty`]) takes none of these paths: the
//!   choice is made per draw and per triangle, never per pixel.

pub(crate) mod common;
pub(crate) mod lanes;
pub(crate) mod mask;
pub(crate) mod reference;
