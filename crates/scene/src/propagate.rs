//! The transform system: local transforms and parents → global transforms.

use glam::DMat4;
use hecs::{Entity, World};
use std::collections::HashMap;

use crate::components::{GlobalTransform, Parent, Transform};

/// What [`propagate_transforms`] could not resolve.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct HierarchyReport {
    /// Entities on (or below) a parent cycle: they get no [`GlobalTransform`] and are not drawn.
    pub cycles: Vec<Entity>,
    /// Entities whose parent no longer exists: they are treated as roots.
    pub dangling: Vec<Entity>,
}

enum State {
    Pending(DMat4, Option<Entity>),
    Visiting,
    Done(DMat4),
    Cyclic,
}

/// Computes the [`GlobalTransform`] of every entity that has a [`Transform`] or a [`Parent`]:
/// `global = global(parent) · local`, where a missing `Transform` is the identity.
///
/// Runs in time linear in the number of such entities; parent cycles are detected, reported and
/// left without a global transform.
pub fn propagate_transforms(world: &mut World) -> HierarchyReport {
    let mut states: HashMap<Entity, State> = HashMap::new();
    let mut report = HierarchyReport::default();
    for (e, t, p) in world.query_mut::<(Entity, Option<&Transform>, Option<&Parent>)>() {
        if t.is_some() || p.is_some() {
            let local = t.map_or(DMat4::IDENTITY, Transform::matrix);
            states.insert(e, State::Pending(local, p.map(Parent::entity)));
        }
    }
    let entities: Vec<Entity> = states.keys().copied().collect();
    // One path buffer for every walk (no allocation per entity).
    let mut path = Vec::new();
    for e in entities {
        resolve(world, &mut states, e, &mut path, &mut report);
    }
    for (e, state) in states {
        match state {
            State::Done(m) => {
                let _ = world.insert_one(e, GlobalTransform(m));
            }
            _ => {
                let _ = world.remove_one::<GlobalTransform>(e);
                report.cycles.push(e);
            }
        }
    }
    report.cycles.sort();
    report.dangling.sort();
    report
}

/// Resolves `start` and every ancestor it needs, iteratively (deep hierarchies cannot overflow
/// the stack), walking up through `path` (left empty).
fn resolve(
    world: &World,
    states: &mut HashMap<Entity, State>,
    start: Entity,
    path: &mut Vec<(Entity, DMat4)>,
    report: &mut HierarchyReport,
) {
    path.clear();
    let mut at = start;
    let base = loop {
        match states.get(&at) {
            Some(State::Done(m)) => break Some(*m),
            Some(State::Cyclic) | Some(State::Visiting) => break None,
            Some(State::Pending(local, parent)) => {
                let (local, parent) = (*local, *parent);
                states.insert(at, State::Visiting);
                path.push((at, local));
                match parent {
                    None => break Some(DMat4::IDENTITY),
                    Some(p) if !world.contains(p) => {
                        report.dangling.push(at);
                        break Some(DMat4::IDENTITY);
                    }
                    Some(p) => at = p,
                }
            }
            // A parent without Transform or Parent: a root at the identity.
            None => break Some(DMat4::IDENTITY),
        }
    };
    let mut global = base;
    for (e, local) in path.drain(..).rev() {
        global = global.map(|g| g * local);
        states.insert(e, global.map_or(State::Cyclic, State::Done));
    }
}
