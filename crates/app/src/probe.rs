//! Read-only probes of what the app computes for its views and windows, for tests and
//! tools that drive the app from outside the crate: where the 3D view's default camera,
//! legend and grab handles are, what a ground point hits, the presentation overlay's text
//! and orbit step, the top view's labels and scale bar, the plots' curves, the file-dialog switch, the recording sizes. These
//! are the functions the views themselves call, re-exported, not copies.

pub use crate::files::{dialog_blocker, dialog_blocker_in};
pub use crate::interact::{handle_km, hit_test, tidy};
pub use crate::panels::{
    profile_series, success_series, track_profile_series, viewed_iteration_marked,
};
pub use crate::panes::layout as pane_layout;
pub use crate::present::{best_text, orbit_framed, orbit_step};
pub use crate::record::{
    GIF_FPS, GIF_SIDE_PX, GIF_SIZE, MAX_FLIGHT_FRAMES, annotation_for, camera_for,
    default_gif_settings, flight_frame_times, parse_size,
};
pub use crate::rival::{GHOST_LABEL, length_curves, pane_titles};
pub use crate::topview::{
    SCALE_BAR_MAX_PX, TOP_ZOOM_PER_NOTCH, TopLabels, TopTransform, rects_overlap, scale_bar,
    scale_bar_km, scale_bar_label, top_labels,
};
pub use crate::view_cache::PLOT_PROFILE_POINTS;
pub use crate::view3d::{
    GrabHandle, HANDLE_LIFT_PX, default_camera, fitted_clear_of_legend, grab_handles, legend_rect,
    pick_ground,
};
