//! Training commands (`gentlegrip train …`): each builds its dataset from the
//! simulator, trains a model, and saves weights with a metrics report.

pub mod biotac_data;
pub mod biotac_detector;
pub mod firm_grasp;
pub mod lsds_severity;
pub mod lsds_slip;
pub mod vit_material;

/// An epoch reporter for the libraries' training loops (`(epoch, epochs,
/// loss)`, or batches for a loop whose epochs are long), shown as the stage
/// `training` with the loss as its detail.
pub(crate) fn epoch_reporter<'a>(
    progress: &'a crate::experiment::ProgressFn<'a>,
) -> impl Fn(usize, usize, f64) + 'a {
    move |epoch, epochs, loss| {
        let detail = format!("loss {loss:.4}");
        progress(crate::experiment::Progress {
            done: epoch as u64,
            total: epochs as u64,
            label: "training",
            detail: &detail,
        });
    }
}

/// A trial reporter for the simulation that builds a training set (`(done,
/// total)` trials), shown as the stage `simulating`.
pub(crate) fn simulation_reporter<'a>(
    progress: &'a crate::experiment::ProgressFn<'a>,
) -> impl Fn(usize, usize) + Sync + 'a {
    move |done, total| {
        progress(crate::experiment::Progress {
            done: done as u64,
            total: total as u64,
            label: "simulating",
            detail: "",
        });
    }
}
