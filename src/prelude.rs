//! The traits and key types of every crate, for `use sweep::prelude::*;`.

#[doc(no_inline)]
pub use sweep_core::prelude::*;
#[doc(no_inline)]
pub use sweep_world::{OfficeGenerator, World};
