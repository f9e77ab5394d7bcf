//! Training commands (`gentlegrip train …`): each builds its dataset from the
//! simulator, trains a model, and saves weights with a metrics report.

pub mod biotac_data;
pub mod biotac_detector;
pub mod firm_grasp;
pub mod lsds_severity;
pub mod lsds_slip;
