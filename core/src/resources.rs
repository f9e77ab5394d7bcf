//! Things a host hands to stages at start: simulator ports, bus handles, loaded models.

use std::any::{Any, type_name};

/// A bag of values keyed by type, offered to every stage's [`crate::Lifecycle::start`].
///
/// The host (the CLI, an experiment runner, a hardware binary) puts in what its
/// stages may need — for example the simulator's contact-state port, or an I²C bus —
/// and a stage takes or borrows what it asks for. A stage that finds nothing it
/// needs fails its start with [`crate::ErrorKind::MissingResource`], naming the type.
#[derive(Default)]
pub struct Resources {
    items: Vec<Box<dyn Any + Send>>,
}

impl Resources {
    /// An empty bag.
    pub fn new() -> Self {
        Self::default()
    }
    /// Add a value; a later `take::<T>()` returns the first one added of that type.
    pub fn insert<T: Any + Send>(&mut self, value: T) -> &mut Self {
        self.items.push(Box::new(value));
        self
    }
    /// Builder-style [`Resources::insert`].
    pub fn with<T: Any + Send>(mut self, value: T) -> Self {
        self.insert(value);
        self
    }
    /// Remove and return the first value of type `T`.
    pub fn take<T: Any + Send>(&mut self) -> Option<T> {
        let i = self.items.iter().position(|b| b.is::<T>())?;
        self.items.swap_remove(i).downcast::<T>().ok().map(|b| *b)
    }
    /// Borrow the first value of type `T`.
    pub fn get<T: Any + Send>(&self) -> Option<&T> {
        self.items.iter().find_map(|b| b.downcast_ref::<T>())
    }
    /// Borrow the first value of type `T` mutably.
    pub fn get_mut<T: Any + Send>(&mut self) -> Option<&mut T> {
        self.items.iter_mut().find_map(|b| b.downcast_mut::<T>())
    }
    /// The name of `T`, for error messages.
    pub fn name_of<T>() -> &'static str {
        type_name::<T>()
    }
}

impl std::fmt::Debug for Resources {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "Resources({} item(s))", self.items.len())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn take_by_type() {
        let mut r = Resources::new().with(3_u32).with("port");
        assert_eq!(r.get::<&str>(), Some(&"port"));
        assert_eq!(r.take::<u32>(), Some(3));
        assert_eq!(r.take::<u32>(), None);
    }
}
