//! The window's layout: the space the panels take, which the view leaves free.

/// Width [logical px] the panels take on the left (the view is centred in the rest).
pub const PANEL_WIDTH: f32 = 330.0;

/// Height of the plot strip at the bottom [logical px].
pub const PLOTS_HEIGHT: f32 = 210.0;
