//! Panels, one file each: the menu bar (top), the controls (left: scenario, run
//! controls, parameters, layers, help), the plots (right), the bottom bar (timeline and
//! status line), and the inspector in its own place at the bottom of the controls. They read the app
//! (`&IacaApp`) and push commands into a `&mut CommandSink`; a widget that needs a `&mut`
//! value gets a local copy, and a change becomes a command.

mod bottom_bar;
mod compare;
mod controls;
mod help;
mod inspector;
mod layers;
mod menu_bar;
mod params;
mod plots;
mod scenario;
mod windows;

pub use bottom_bar::bottom_bar_ui;
pub use controls::controls_ui;
pub(crate) use layers::fly_button_ui;
pub use menu_bar::menu_bar_ui;
pub use plots::{
    plots_ui, profile_series, success_series, track_profile_series, viewed_iteration_marked,
};
pub use windows::windows_ui;
