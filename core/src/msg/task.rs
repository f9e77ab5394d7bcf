/// What the surrounding application asks of the grasp this tick.
///
/// The pipeline does not plan arm motion; the application (or a simulated
/// scenario) says which phase the task is in, and stages react to it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TaskPhase {
    /// Nothing to do: keep the gripper where it is.
    #[default]
    Idle,
    /// Close onto the object and establish a grasp.
    Grasp,
    /// The arm is lifting the object.
    Lift,
    /// The arm holds still or moves the object (pouring, rotating, shaking).
    Hold,
    /// Open the gripper.
    Release,
}

/// Task-level input to one tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TaskContext {
    /// The current phase.
    pub phase: TaskPhase,
    /// A wrist angle the application requests, radians, if any (force targets may override it).
    pub wrist_angle_rad: Option<f64>,
}

impl TaskContext {
    /// A context in `phase` with no wrist request.
    pub const fn in_phase(phase: TaskPhase) -> Self {
        TaskContext {
            phase,
            wrist_angle_rad: None,
        }
    }
}
