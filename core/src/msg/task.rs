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

/// The name of an object class (a produce class such as `apple`), held inline
/// so a [`TaskContext`] stays `Copy` and passing it never allocates: at most
/// [`ClassName::MAX_BYTES`] bytes of UTF-8.
#[derive(Clone, Copy, PartialEq, Eq, Hash)]
pub struct ClassName {
    len: u8,
    bytes: [u8; ClassName::MAX_BYTES],
}

impl ClassName {
    /// Longest name, bytes.
    pub const MAX_BYTES: usize = 31;

    /// `name` as a class name, or `None` if it is empty or longer than
    /// [`Self::MAX_BYTES`] bytes.
    pub fn new(name: &str) -> Option<Self> {
        let src = name.as_bytes();
        if src.is_empty() || src.len() > Self::MAX_BYTES {
            return None;
        }
        let mut bytes = [0u8; Self::MAX_BYTES];
        bytes[..src.len()].copy_from_slice(src);
        Some(ClassName {
            len: src.len() as u8,
            bytes,
        })
    }

    /// The name.
    pub fn as_str(&self) -> &str {
        // Built only from a whole &str, so the bytes are valid UTF-8.
        std::str::from_utf8(&self.bytes[..usize::from(self.len)]).unwrap_or("")
    }
}

impl std::fmt::Debug for ClassName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{:?}", self.as_str())
    }
}

impl std::fmt::Display for ClassName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

/// Task-level input to one tick.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TaskContext {
    /// The current phase.
    pub phase: TaskPhase,
    /// A wrist angle the application requests, radians, if any (force targets may override it).
    pub wrist_angle_rad: Option<f64>,
    /// The class of the object being grasped, if the application knows it (paper
    /// 003 gets it from vision before the approach; the simulator passes the
    /// object's own class). Estimators with class priors read it.
    pub object_class: Option<ClassName>,
}

impl TaskContext {
    /// A context in `phase` with no wrist request and no object class.
    pub const fn in_phase(phase: TaskPhase) -> Self {
        TaskContext {
            phase,
            wrist_angle_rad: None,
            object_class: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::ClassName;

    #[test]
    fn class_names_round_trip_and_refuse_what_does_not_fit() {
        assert_eq!(
            ClassName::new("apple").map(|c| c.to_string()),
            Some("apple".into())
        );
        assert_eq!(
            ClassName::new("pêche").map(|c| c.to_string()),
            Some("pêche".into())
        );
        assert!(ClassName::new("").is_none());
        assert!(ClassName::new(&"x".repeat(ClassName::MAX_BYTES)).is_some());
        assert!(ClassName::new(&"x".repeat(ClassName::MAX_BYTES + 1)).is_none());
        assert_ne!(ClassName::new("apple"), ClassName::new("apples"));
    }
}
