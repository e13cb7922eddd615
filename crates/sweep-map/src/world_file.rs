//! The world file of a segmented map: JSON naming the map (its ROS YAML) and the label
//! image, with the sectors and doors found, for people and other tools to read. Loading
//! it reads the map and the labels and derives the doors again (so the file's lists are
//! informative; the label image is the truth). See docs/maps.md for the format.

use crate::error::Error;
use crate::world::SegmentedMap;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use sweep_core::{Point2, Real, Rect};

/// The format's name, in the file's `format` field.
pub const FORMAT: &str = "sweep-map-world";

/// A world file's contents.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct WorldFile {
    /// Always [`FORMAT`].
    pub format: String,
    /// Format version (1).
    pub version: u32,
    /// The ROS map_server YAML of the map, relative to the world file's folder.
    pub map: PathBuf,
    /// The 16-bit label image, relative to the world file's folder.
    pub labels: PathBuf,
    /// The segmentation method that made the labels.
    pub method: String,
    /// The sectors.
    pub sectors: Vec<SectorEntry>,
    /// The doors.
    pub doors: Vec<DoorEntry>,
}

/// A sector in a world file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct SectorEntry {
    /// "S1", … (label k).
    pub name: String,
    /// Its label in the label image.
    pub label: u16,
    /// Bounding box (in meters).
    pub rect: Rect,
    /// Centre point (in meters).
    pub centre: Point2,
    /// Cluttering coefficient.
    pub cluttering: Real,
    /// Free area (in m²).
    pub area: Real,
}

/// A door in a world file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[non_exhaustive]
pub struct DoorEntry {
    /// "Da,b".
    pub name: String,
    /// The names of its two sectors.
    pub sectors: [String; 2],
    /// Centre (in meters).
    pub centre: Point2,
    /// Width (in meters); the door circle's radius is half of it.
    pub width: Real,
    /// Prior probability of being open.
    pub open_probability: Real,
}

impl WorldFile {
    /// The world file of `map`, naming `map_yaml` and `labels` (as given).
    #[must_use]
    pub fn describe(map: &SegmentedMap, map_yaml: &Path, labels: &Path, method: &str) -> Self {
        let sectors = map
            .sectors()
            .iter()
            .enumerate()
            .map(|(k, s)| SectorEntry {
                name: s.name.clone(),
                label: (k + 1) as u16,
                rect: s.rect,
                centre: s.centre,
                cluttering: s.cluttering,
                area: s.area,
            })
            .collect();
        let doors = map
            .doors()
            .iter()
            .map(|d| DoorEntry {
                name: d.name.clone(),
                sectors: d.sectors.map(|s| map.sectors()[s.index()].name.clone()),
                centre: d.circle.centre,
                width: d.width,
                open_probability: d.open_probability,
            })
            .collect();
        Self {
            format: FORMAT.into(),
            version: 1,
            map: map_yaml.to_owned(),
            labels: labels.to_owned(),
            method: method.into(),
            sectors,
            doors,
        }
    }

    /// Writes the file as pretty JSON.
    ///
    /// # Errors
    ///
    /// [`Error::Io`] when it cannot be written.
    pub fn save(&self, path: impl AsRef<Path>) -> Result<(), Error> {
        let path = path.as_ref();
        let text = serde_json::to_string_pretty(self).map_err(|source| Error::WorldFile {
            path: path.to_owned(),
            source,
        })?;
        std::fs::write(path, text + "\n").map_err(|e| Error::io(path, e))
    }

    /// Reads a world file and builds its world: loads the map and the label image it
    /// names (relative to the file's folder).
    ///
    /// # Errors
    ///
    /// [`Error::WorldFile`] for bad JSON, [`Error::InvalidField`] for another format or
    /// version, and whatever loading the map or labels reports.
    pub fn load(path: impl AsRef<Path>) -> Result<SegmentedMap, Error> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
        let file: Self = serde_json::from_str(&text).map_err(|source| Error::WorldFile {
            path: path.to_owned(),
            source,
        })?;
        if file.format != FORMAT || file.version != 1 {
            return Err(Error::InvalidField {
                path: path.to_owned(),
                field: "format",
                problem: format!(
                    "must be {FORMAT:?} version 1, got {:?} version {}",
                    file.format, file.version
                ),
            });
        }
        let dir = path.parent().unwrap_or(Path::new("."));
        let grid = crate::load_ros_map(dir.join(&file.map))?;
        let (w, h, labels) = crate::read_label_image(dir.join(&file.labels))?;
        if (w, h) != (grid.width(), grid.height()) {
            return Err(Error::SizeMismatch {
                what: file.labels.display().to_string(),
                got: (w, h),
                expected: (grid.width(), grid.height()),
            });
        }
        SegmentedMap::from_labels(grid, &labels)
    }
}
