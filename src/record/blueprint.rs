//! The viewer's layout: a Rerun blueprint that opens on the plane from above
//! (the paper's Figures 7-13), with the plots' axes set so they read at a
//! glance: Figure 9 ranged on the safety distance, the plan time on a log
//! scale, and every time axis over the whole run.
//!
//! The Rust SDK 0.36 builds containers and views but cannot set a time
//! series' or a state timeline's properties (`View::add_property` is
//! crate-private). So the blueprint goes out as one blueprint store in two
//! parts: the SDK's layout, captured in memory, then the properties logged
//! under each view's blueprint path (`view/<id>/ScalarAxis`, `…/TimeAxis`,
//! where the viewer reads them), then the SDK's activation command.
//!
//! Limitations: the properties' archetype names are the viewer 0.36's; a
//! viewer that does not know them shows its default axes.

use rerun::blueprint::components::{LinkAxis, PanelState, PlayState};
use rerun::blueprint::{
    Blueprint, BlueprintActivation, BlueprintPanel, ContainerLike, Horizontal, SelectionPanel,
    Spatial2DView, Spatial3DView, StateTimelineView, TextLogView, TimePanel, TimeSeriesView,
    Vertical,
};
use rerun::external::re_sdk_types::blueprint::archetypes::{
    PlotLegend, ScalarAxis, TimeAxis, VisualBounds2D,
};
use rerun::log::LogMsg;
use rerun::{AsComponents, EntityPath, RecordingStream, RecordingStreamBuilder};

/// Figure 9's vertical range, in safety distances: the safety line at a
/// tenth of the height, the approaches to it filling the plot (far nodes,
/// hundreds of millimetres off, run above it; the user can zoom out).
const CLEARANCE_RANGE_SAFETIES: f64 = 10.0;

/// The plan-time plot's range in log10 µs: 1 µs to 10 ms.
pub(super) const PLAN_TIME_LOG_RANGE: [f64; 2] = [0.0, 4.0];

/// A view property: the archetype logged at `view/<id>/<archetype name>`.
struct Property {
    path: EntityPath,
    archetype: Box<dyn AsComponents>,
}

impl Property {
    fn time_axis(view: &ContainerLike, axis: TimeAxis) -> Self {
        Self {
            path: view_path(view).join(&EntityPath::from_single_string("TimeAxis")),
            archetype: Box::new(axis),
        }
    }

    fn visual_bounds(view: &ContainerLike, [x, y]: [[f64; 2]; 2]) -> Self {
        Self {
            path: view_path(view).join(&EntityPath::from_single_string("VisualBounds2D")),
            archetype: Box::new(VisualBounds2D::new(rerun::datatypes::Range2D {
                x_range: x.into(),
                y_range: y.into(),
            })),
        }
    }

    fn legend_hidden(view: &ContainerLike) -> Self {
        Self {
            path: view_path(view).join(&EntityPath::from_single_string("PlotLegend")),
            archetype: Box::new(PlotLegend::new().with_visible(false)),
        }
    }

    fn scalar_axis(view: &ContainerLike, [lo, hi]: [f64; 2]) -> Self {
        Self {
            path: view_path(view).join(&EntityPath::from_single_string("ScalarAxis")),
            archetype: Box::new(
                ScalarAxis::new().with_range(rerun::components::Range1D::new(lo, hi)),
            ),
        }
    }
}

/// The layout and the properties of its views.
struct Layout {
    blueprint: Blueprint,
    properties: Vec<Property>,
}

/// The blueprint path of a view (`view/<id>`).
fn view_path(view: &ContainerLike) -> EntityPath {
    match view {
        ContainerLike::View(v) => v.blueprint_path(),
        // Containers are not given properties here.
        _ => EntityPath::root(),
    }
}

/// The time axis over the whole run as it grows (the viewer's default for
/// runs over a minute is the cursor ± 30 s).
fn whole_run() -> TimeAxis {
    TimeAxis::new().with_view_range(rerun::datatypes::TimeRange::EVERYTHING)
}

/// What the views show and how: the scene's safety distance and one metre
/// in the plots' (the scene's) units, and the top view's frame.
pub(super) struct Axes {
    pub safety: f64,
    pub metre: f64,
    pub top_frame: [[f64; 2]; 2],
}

/// The views, their arrangement and their axes.
fn layout(axes: &Axes) -> Layout {
    let &Axes {
        safety,
        metre,
        top_frame,
    } = axes;
    let mut properties = Vec::new();
    // A plot over the whole run, with its vertical range when given.
    let mut plot = |view: ContainerLike, y: Option<[f64; 2]>| -> ContainerLike {
        properties.push(Property::time_axis(&view, whole_run()));
        properties.extend(y.map(|range| Property::scalar_axis(&view, range)));
        view
    };
    let clearance = plot(
        TimeSeriesView::new("Clearance per key node (Figure 9)")
            .with_origin("/plots/clearance")
            .into(),
        Some([0.0, CLEARANCE_RANGE_SAFETIES * safety]),
    );
    let plan_time = plot(
        TimeSeriesView::new("Plan time (log10 µs: 1 = 10 µs, 2 = 100 µs, 3 = 1 ms)")
            .with_origin("/plots/plan_time")
            .into(),
        Some(PLAN_TIME_LOG_RANGE),
    );
    let tracking = plot(
        TimeSeriesView::new("Tracking error (rad)")
            .with_origin("/plots/tracking_error")
            .into(),
        None,
    );
    let radius = plot(
        TimeSeriesView::new("Min radius of curvature")
            .with_origin("/plots/min_radius")
            .into(),
        // A straight path's radius is unbounded; the bends are what matter.
        Some([0.0, metre]),
    );
    // Twenty series: the legend would cover the start of the run. Hovering a
    // line names its node; the red one is the safety distance.
    properties.push(Property::legend_hidden(&clearance));
    // The state lane spans the whole timeline only when linked to the global
    // time axis; on its own it keeps the range of its first frame.
    let mode: ContainerLike = StateTimelineView::new("Controller mode")
        .with_origin("/events/mode")
        .into();
    properties.push(Property::time_axis(
        &mode,
        TimeAxis::new().with_link(LinkAxis::LinkToGlobal),
    ));

    let top: ContainerLike = Spatial2DView::new("Top view").with_origin("/top").into();
    properties.push(Property::visual_bounds(&top, top_frame));

    let root = Horizontal::new([
        // The plane from above first and large, as the paper draws it.
        Vertical::new([
            top,
            mode,
            TextLogView::new("Events")
                .with_contents(["+ /events", "+ /planner"])
                .into(),
        ])
        .with_row_shares([6.0, 1.0, 2.0])
        .into(),
        Vertical::new([
            Spatial3DView::new("World (3-D)")
                .with_origin("/world")
                .into(),
            clearance,
            plan_time,
            tracking,
            radius,
        ])
        .with_row_shares([3.0, 2.0, 1.0, 1.0, 1.0])
        .into(),
    ])
    .with_column_shares([3.0, 2.0]);
    // Open on the simulated-time timeline, at the latest data (a file opens
    // at its end), with the side panels out of the way of the views.
    let blueprint = Blueprint::new(root)
        .with_time_panel(
            TimePanel::new()
                .with_timeline("sim_time")
                .with_play_state(PlayState::Following)
                .with_state(PanelState::Collapsed),
        )
        .with_blueprint_panel(BlueprintPanel::new().with_state(PanelState::Collapsed))
        .with_selection_panel(SelectionPanel::new().with_state(PanelState::Collapsed));
    Layout {
        blueprint,
        properties,
    }
}

/// Sends the layout, with its views' properties, as the recording's active
/// blueprint.
pub(super) fn send(rec: &RecordingStream, axes: &Axes) -> rerun::RecordingStreamResult<()> {
    let Layout {
        blueprint,
        properties,
    } = layout(axes);
    let app = rec
        .store_info()
        .map(|info| info.application_id().clone())
        .unwrap_or_else(|| "gtvp".into());

    // The SDK's layout, captured: one blueprint store and its activation.
    let (capture, captured) = RecordingStreamBuilder::new(app.clone()).memory()?;
    blueprint.send(&capture, BlueprintActivation::default())?;
    let mut activation = None;
    let mut store = None;
    let mut msgs = Vec::new();
    for msg in captured.take() {
        match msg {
            LogMsg::BlueprintActivationCommand(cmd) => activation = Some(cmd),
            msg if msg.store_id().kind() == rerun::StoreKind::Blueprint => {
                store.get_or_insert_with(|| msg.store_id().clone());
                msgs.push(msg);
            }
            _ => {}
        }
    }
    let (Some(activation), Some(store)) = (activation, store) else {
        // Nothing captured: the SDK's own send, without the properties.
        return layout(axes)
            .blueprint
            .send(rec, BlueprintActivation::default());
    };

    // The properties, logged into the same blueprint store.
    let (props, logged) = RecordingStreamBuilder::new(app)
        .recording_id(store.recording_id().clone())
        .blueprint()
        .memory()?;
    props.set_time_sequence("blueprint", 0);
    for p in &properties {
        props.log(p.path.clone(), p.archetype.as_ref())?;
    }
    msgs.extend(
        logged
            .take()
            .into_iter()
            .filter(|m| matches!(m, LogMsg::ArrowMsg(id, _) if *id == store)),
    );
    rec.send_blueprint(msgs, activation);
    Ok(())
}
