//! Putting a loaded glTF asset into a world.

use hecs::{Entity, World};
use material::Material;

use crate::auto_shading::ShadingChoice;

use crate::components::{LightSource, Name, Parent, Shading, Transform};
use crate::gltf::GltfAsset;

/// Per-object overrides applied while spawning (a scene file's `[[object]]` fields).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SpawnOptions {
    /// Replaces every primitive's material.
    pub material: Option<Material>,
    /// Gives every primitive this shading (a fixed mode or `auto`).
    pub shading: Option<ShadingChoice>,
}

/// Spawns `asset` under a new root entity with transform `root` and returns the root.
///
/// Every node becomes an entity (with its local [`Transform`], a [`Name`], its light as a
/// [`LightSource`] in node space and its camera), parented to its parent node or to the root;
/// every primitive becomes a child entity of its node with the mesh, the material, its
/// [`material::Textures`] (only when it has any) and the optional shading override.
pub fn spawn_asset(world: &mut World, asset: &GltfAsset, root: Transform, name: &str, opts: SpawnOptions) -> Entity {
    let root_e = world.spawn((root, Name(name.to_string())));
    let mut node_entities: Vec<Entity> = Vec::with_capacity(asset.nodes.len());
    for node in &asset.nodes {
        // Parents come before their children (the loader orders the nodes so), and fresh
        // entities cannot close a cycle: linked directly, without `set_parent`'s walk up the
        // ancestors, which would make a deep chain quadratic.
        let parent = node.parent.and_then(|p| node_entities.get(p).copied()).unwrap_or(root_e);
        let e = world.spawn((node.transform, Name(format!("{name}/{}", node.name)), Parent(parent)));
        if let Some(light) = node.light {
            let _ = world.insert_one(e, LightSource(light));
        }
        if let Some(cam) = node.camera {
            let _ = world.insert_one(e, cam);
        }
        for (i, prim) in node.primitives.iter().enumerate() {
            let material = opts.material.unwrap_or(prim.material);
            let p = world.spawn((prim.mesh.clone(), material, Name(format!("{name}/{}/{i}", node.name)), Parent(e)));
            if !prim.textures.is_empty() {
                let _ = world.insert_one(p, prim.textures.clone());
            }
            if let Some(s) = opts.shading {
                let _ = world.insert_one(p, Shading(s));
            }
        }
        node_entities.push(e);
    }
    root_e
}
