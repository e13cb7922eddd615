//! Shortest paths over a sector–door graph: moved to `sweep-core`, where the
//! [`TopologicalLayer`](sweep_core::TopologicalLayer) every world type holds is built on
//! them. Re-exported here so that `sweep_world::paths::ShortestPaths` keeps working.

pub use sweep_core::paths::ShortestPaths;
