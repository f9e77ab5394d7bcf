//! Evaluations on recorded data (`gentlegrip eval …`): each trains and scores a
//! model on a dataset file the user points to.

pub mod bts3;
pub mod lsds;
