//! Which systems an effect's plugin schedules, read from the schedules themselves: what tests
//! and diagnostics compare against, never a list kept by hand.

use super::effects::plugin_for;
use super::sets::AcousticSchedule;
use crate::scene::Effect;
use bevy::prelude::*;

/// The systems an effect's plugin adds (function names without path or generics), read from
/// the schedules of an app that holds that plugin alone: for tests and diagnostics that inspect
/// a schedule, never a list kept by hand.
pub fn systems_of(effect: Effect) -> Vec<String> {
    let with = scheduled_systems(Some(effect));
    // What an app has without any effect (bevy's own bookkeeping) is not the effect's.
    let without = scheduled_systems(None);
    with.into_iter().filter(|n| !without.contains(n)).collect()
}

/// The system names in FixedUpdate and the acoustic sub-step of an app holding only `effect`.
fn scheduled_systems(effect: Option<Effect>) -> Vec<String> {
    let mut app = App::empty();
    app.init_schedule(FixedUpdate)
        .init_schedule(AcousticSchedule);
    if let Some(e) = effect {
        plugin_for::<2>(e).install(&mut app);
    }
    app.world_mut().resource_scope(
        |world, mut schedules: Mut<bevy::ecs::schedule::Schedules>| {
            let mut names = vec![];
            for (_, schedule) in schedules.iter_mut() {
                schedule
                    .initialize(world)
                    .expect("an effect's systems form a valid schedule");
                for (_, system) in schedule.systems().expect("initialised above") {
                    let full = system.name().as_string();
                    let path = full.split('<').next().unwrap_or(&full);
                    names.push(path.rsplit("::").next().unwrap_or(path).to_owned());
                }
            }
            names.sort();
            names.dedup();
            names
        },
    )
}
