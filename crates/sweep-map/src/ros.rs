//! ROS map_server maps: the YAML description and its PGM or PNG image.
//!
//! Fields: `image` (relative to the YAML file), `resolution` (meters per pixel, > 0),
//! `origin` ([x, y, yaw] of the lower-left pixel; a yaw other than 0 is refused),
//! `negate` (0/1 or a boolean, default 0), `occupied_thresh` and `free_thresh` (in
//! [0, 1], free < occupied; defaults 0.65 and 0.196) and `mode` (`trinary`, the default,
//! `scale` or `raw`).
//!
//! A pixel's occupancy is p = (255 − v) / 255 for its grey value v (the mean of the
//! colour channels; alpha ignored), or v / 255 when `negate` is set. In `trinary` and
//! `scale` modes p > `occupied_thresh` is occupied, p < `free_thresh` free, anything
//! else unknown (a scale value is only ever "unknown" here: the grid has three states).
//! In `raw` mode the value itself is the occupancy in percent: v ≤ 100 is compared with
//! the thresholds as v / 100, v > 100 is unknown.

use crate::error::Error;
use crate::grid::{Cell, OccupancyGrid};
use std::io::Cursor;
use std::path::{Path, PathBuf};
use sweep_core::{Point2, Real};
use yaml_rust2::{Yaml, YamlLoader};

/// How an image's values become occupancy (the map_server `mode`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Mode {
    /// Free, occupied or unknown by the two thresholds.
    #[default]
    Trinary,
    /// As trinary here (values between the thresholds are unknown).
    Scale,
    /// The pixel value is the occupancy in percent.
    Raw,
}

/// The fields of a map_server YAML file.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct MapMetadata {
    /// The image file, as written in the YAML (relative to the YAML's folder).
    pub image: PathBuf,
    /// Meters per pixel (> 0).
    pub resolution: Real,
    /// World position of the lower-left pixel's corner (in meters).
    pub origin: Point2,
    /// Whether white means occupied.
    pub negate: bool,
    /// Occupancy above which a pixel is occupied.
    pub occupied_thresh: Real,
    /// Occupancy below which a pixel is free.
    pub free_thresh: Real,
    /// How pixel values are read.
    pub mode: Mode,
}

impl MapMetadata {
    /// Metadata for `image` at `resolution` with map_server's defaults.
    #[must_use]
    pub fn new(image: impl Into<PathBuf>, resolution: Real) -> Self {
        Self {
            image: image.into(),
            resolution,
            origin: Point2::origin(),
            negate: false,
            occupied_thresh: 0.65,
            free_thresh: 0.196,
            mode: Mode::Trinary,
        }
    }
}

/// Limits of the loader, so that a hostile file cannot make it allocate without bound.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub struct LoadOptions {
    /// The largest image accepted, in pixels (default 100 million).
    pub max_pixels: u64,
    /// The largest YAML file accepted, in bytes (default 64 KiB).
    pub max_yaml_bytes: u64,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            max_pixels: 100_000_000,
            max_yaml_bytes: 64 * 1024,
        }
    }
}

impl LoadOptions {
    /// Options with at most `max_pixels` pixels per image.
    #[must_use]
    pub fn with_max_pixels(mut self, max_pixels: u64) -> Self {
        self.max_pixels = max_pixels;
        self
    }
}

pub(crate) fn read_limited(path: &Path, limit: u64) -> Result<Vec<u8>, Error> {
    let meta = std::fs::metadata(path).map_err(|e| Error::io(path, e))?;
    if meta.len() > limit {
        return Err(Error::FileTooLarge {
            path: path.to_owned(),
            bytes: meta.len(),
            limit,
        });
    }
    std::fs::read(path).map_err(|e| Error::io(path, e))
}

fn number(doc: &Yaml, path: &Path, field: &'static str) -> Result<Option<Real>, Error> {
    match &doc[field] {
        Yaml::BadValue | Yaml::Null => Ok(None),
        Yaml::Integer(i) => Ok(Some(*i as Real)),
        y @ Yaml::Real(_) => y.as_f64().map(Some).ok_or_else(|| Error::InvalidField {
            path: path.to_owned(),
            field,
            problem: "is not a number".into(),
        }),
        other => Err(Error::InvalidField {
            path: path.to_owned(),
            field,
            problem: format!("must be a number, got {other:?}"),
        }),
    }
}

fn invalid(path: &Path, field: &'static str, problem: impl Into<String>) -> Error {
    Error::InvalidField {
        path: path.to_owned(),
        field,
        problem: problem.into(),
    }
}

/// Parses and checks map_server YAML text; `path` names the file in errors.
///
/// # Errors
///
/// [`Error::Yaml`] for text that does not parse or is not a mapping,
/// [`Error::MissingField`] without `image` or `resolution`, [`Error::InvalidField`] for
/// a resolution that is not > 0, thresholds outside [0, 1] or out of order
/// (free ≥ occupied), an origin that is not three numbers or has a yaw, an unknown mode.
pub fn parse_metadata(text: &str, path: &Path) -> Result<MapMetadata, Error> {
    let docs = YamlLoader::load_from_str(text).map_err(|e| Error::Yaml {
        path: path.to_owned(),
        message: e.to_string(),
    })?;
    let doc = docs.first().ok_or_else(|| Error::Yaml {
        path: path.to_owned(),
        message: "empty document".into(),
    })?;
    if !matches!(doc, Yaml::Hash(_)) {
        return Err(Error::Yaml {
            path: path.to_owned(),
            message: "the document is not a mapping".into(),
        });
    }
    let image = match &doc["image"] {
        Yaml::String(s) if !s.trim().is_empty() => PathBuf::from(s.trim()),
        Yaml::BadValue | Yaml::Null => {
            return Err(Error::MissingField {
                path: path.to_owned(),
                field: "image",
            });
        }
        other => {
            return Err(invalid(
                path,
                "image",
                format!("must be a file name, got {other:?}"),
            ));
        }
    };
    let resolution = number(doc, path, "resolution")?.ok_or_else(|| Error::MissingField {
        path: path.to_owned(),
        field: "resolution",
    })?;
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(invalid(
            path,
            "resolution",
            format!("must be > 0, got {resolution}"),
        ));
    }
    let mut meta = MapMetadata::new(image, resolution);
    match &doc["origin"] {
        Yaml::BadValue | Yaml::Null => {}
        Yaml::Array(values) => {
            let nums: Vec<Option<Real>> = values
                .iter()
                .map(|v| match v {
                    Yaml::Integer(i) => Some(*i as Real),
                    Yaml::Real(_) => v.as_f64(),
                    _ => None,
                })
                .collect();
            match nums.as_slice() {
                [Some(x), Some(y), Some(yaw)] if x.is_finite() && y.is_finite() => {
                    if *yaw != 0.0 {
                        return Err(invalid(
                            path,
                            "origin",
                            format!("has yaw {yaw}: rotated maps are not supported"),
                        ));
                    }
                    meta.origin = Point2::new(*x, *y);
                }
                _ => {
                    return Err(invalid(
                        path,
                        "origin",
                        "must be [x, y, yaw], three finite numbers",
                    ));
                }
            }
        }
        other => {
            return Err(invalid(
                path,
                "origin",
                format!("must be [x, y, yaw], got {other:?}"),
            ));
        }
    }
    meta.negate = match &doc["negate"] {
        Yaml::BadValue | Yaml::Null | Yaml::Integer(0) | Yaml::Boolean(false) => false,
        Yaml::Integer(1) | Yaml::Boolean(true) => true,
        other => {
            return Err(invalid(
                path,
                "negate",
                format!("must be 0 or 1, got {other:?}"),
            ));
        }
    };
    for (field, slot) in [
        ("occupied_thresh", &mut meta.occupied_thresh),
        ("free_thresh", &mut meta.free_thresh),
    ] {
        if let Some(v) = number(doc, path, field)? {
            if !(0.0..=1.0).contains(&v) {
                return Err(invalid(path, field, format!("must be in [0, 1], got {v}")));
            }
            *slot = v;
        }
    }
    if meta.free_thresh >= meta.occupied_thresh {
        return Err(invalid(
            path,
            "free_thresh",
            format!(
                "must be below occupied_thresh ({} >= {})",
                meta.free_thresh, meta.occupied_thresh
            ),
        ));
    }
    meta.mode = match &doc["mode"] {
        Yaml::BadValue | Yaml::Null => Mode::Trinary,
        Yaml::String(s) if s == "trinary" => Mode::Trinary,
        Yaml::String(s) if s == "scale" => Mode::Scale,
        Yaml::String(s) if s == "raw" => Mode::Raw,
        other => {
            return Err(invalid(
                path,
                "mode",
                format!("must be trinary, scale or raw, got {other:?}"),
            ));
        }
    };
    Ok(meta)
}

/// The width and height of an image in memory, read from its header alone; `path` names
/// it in errors.
///
/// # Errors
///
/// [`Error::Image`] for bytes that are not an image, [`Error::ImageTooLarge`] above
/// `max_pixels`.
pub(crate) fn image_dimensions(
    bytes: &[u8],
    path: &Path,
    max_pixels: u64,
) -> Result<(u32, u32), Error> {
    let image_err = |source| Error::Image {
        path: path.to_owned(),
        source,
    };
    let reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| image_err(image::ImageError::IoError(e)))?;
    let (w, h) = reader.into_dimensions().map_err(image_err)?;
    if u64::from(w) * u64::from(h) > max_pixels {
        return Err(Error::ImageTooLarge {
            path: path.to_owned(),
            width: w.into(),
            height: h.into(),
            limit: max_pixels,
        });
    }
    Ok((w, h))
}

/// Grey values (row 0 at the top) of an image in memory; `path` names it in errors.
///
/// # Errors
///
/// [`Error::ImageTooLarge`] above `options.max_pixels`, [`Error::Image`] for bytes that
/// are not a PNG or PNM image.
pub fn decode_grey(
    bytes: &[u8],
    path: &Path,
    options: &LoadOptions,
) -> Result<(usize, usize, Vec<u8>), Error> {
    let image_err = |source| Error::Image {
        path: path.to_owned(),
        source,
    };
    let (w, h) = image_dimensions(bytes, path, options.max_pixels)?;
    let mut reader = image::ImageReader::new(Cursor::new(bytes))
        .with_guessed_format()
        .map_err(|e| image_err(image::ImageError::IoError(e)))?;
    let mut limits = image::Limits::default();
    limits.max_image_width = Some(w);
    limits.max_image_height = Some(h);
    limits.max_alloc = Some(options.max_pixels.saturating_mul(8).max(1 << 20));
    reader.limits(limits);
    let img = reader.decode().map_err(image_err)?;
    let grey: Vec<u8> = match img {
        image::DynamicImage::ImageLuma8(g) => g.into_raw(),
        image::DynamicImage::ImageLumaA8(g) => g.pixels().map(|p| p.0[0]).collect(),
        other => other
            .to_rgb8()
            .pixels()
            .map(|p| ((u16::from(p.0[0]) + u16::from(p.0[1]) + u16::from(p.0[2])) / 3) as u8)
            .collect(),
    };
    Ok((w as usize, h as usize, grey))
}

/// The cells of a grey image under a map description's thresholds and mode.
#[must_use]
pub fn classify(grey: &[u8], meta: &MapMetadata) -> Vec<Cell> {
    let mut table = [Cell::Unknown; 256];
    for (v, slot) in table.iter_mut().enumerate() {
        let p = match meta.mode {
            Mode::Raw if v > 100 => None,
            Mode::Raw => Some(v as Real / 100.0),
            Mode::Trinary | Mode::Scale if meta.negate => Some(v as Real / 255.0),
            Mode::Trinary | Mode::Scale => Some((255 - v) as Real / 255.0),
        };
        *slot = match p {
            Some(p) if p > meta.occupied_thresh => Cell::Occupied,
            Some(p) if p < meta.free_thresh => Cell::Free,
            _ => Cell::Unknown,
        };
    }
    grey.iter().map(|&v| table[v as usize]).collect()
}

/// Loads a ROS map_server map: the YAML file and the image it names.
///
/// # Errors
///
/// Everything [`parse_metadata`] and [`decode_grey`] report, and [`Error::Io`] /
/// [`Error::FileTooLarge`] for files that cannot be read.
///
/// # Examples
///
/// ```
/// # let dir = std::env::temp_dir().join(format!("sweep-map-doc-{}", std::process::id()));
/// # std::fs::create_dir_all(&dir).unwrap();
/// use sweep_map::{Cell, OccupancyGrid, load_ros_map, save_ros_map};
/// use sweep_core::Point2;
/// let mut grid = OccupancyGrid::new(8, 5, 0.05, Point2::new(-1.0, 2.0), Cell::Free).unwrap();
/// grid.set(3, 1, Cell::Occupied);
/// grid.set(4, 1, Cell::Unknown);
/// let yaml = dir.join("tiny.yaml");
/// save_ros_map(&grid, &yaml).unwrap();
/// assert_eq!(load_ros_map(&yaml).unwrap(), grid);
/// # std::fs::remove_dir_all(&dir).unwrap();
/// ```
pub fn load_ros_map(yaml: impl AsRef<Path>) -> Result<OccupancyGrid, Error> {
    load_ros_map_with(yaml, &LoadOptions::default())
}

/// [`load_ros_map`] with explicit limits.
///
/// # Errors
///
/// As [`load_ros_map`].
pub fn load_ros_map_with(
    yaml: impl AsRef<Path>,
    options: &LoadOptions,
) -> Result<OccupancyGrid, Error> {
    let yaml = yaml.as_ref();
    let bytes = read_limited(yaml, options.max_yaml_bytes)?;
    let text = String::from_utf8(bytes).map_err(|e| Error::Yaml {
        path: yaml.to_owned(),
        message: format!("not UTF-8: {e}"),
    })?;
    let meta = parse_metadata(&text, yaml)?;
    let image_path = yaml.parent().unwrap_or(Path::new(".")).join(&meta.image);
    if !image_path.is_file() {
        return Err(invalid(
            yaml,
            "image",
            format!("names {}, which does not exist", image_path.display()),
        ));
    }
    // A raw or 16-bit image is at most 8 bytes a pixel; compressed ones are smaller.
    let limit = options.max_pixels.saturating_mul(8).saturating_add(1 << 16);
    let bytes = read_limited(&image_path, limit)?;
    let (w, h, grey) = decode_grey(&bytes, &image_path, options)?;
    OccupancyGrid::from_cells(w, h, meta.resolution, meta.origin, classify(&grey, &meta))
}

/// Loads a plain image (PNG or PGM) at a resolution given in code, with the origin at
/// (0, 0) and ipa_room_segmentation's reading: grey ≥ 250 free, darker occupied.
///
/// # Errors
///
/// As [`decode_grey`], [`Error::Io`] for a file that cannot be read, and
/// [`Error::InvalidParameter`] for a resolution that is not > 0.
pub fn load_image_map(
    image: impl AsRef<Path>,
    resolution: Real,
    options: &LoadOptions,
) -> Result<OccupancyGrid, Error> {
    let path = image.as_ref();
    if !(resolution.is_finite() && resolution > 0.0) {
        return Err(Error::parameter(
            "resolution",
            format!("must be finite and > 0, got {resolution}"),
        ));
    }
    let limit = options.max_pixels.saturating_mul(8).saturating_add(1 << 16);
    let bytes = read_limited(path, limit)?;
    let (w, h, grey) = decode_grey(&bytes, path, options)?;
    OccupancyGrid::from_grey(w, h, resolution, Point2::origin(), &grey)
}

/// Writes `grid` as a map_server pair: `yaml` and, beside it, a PGM of the same stem
/// (free 254, occupied 0, unknown 205; thresholds 0.65 / 0.196, trinary).
///
/// # Errors
///
/// [`Error::Io`] when a file cannot be written.
pub fn save_ros_map(grid: &OccupancyGrid, yaml: impl AsRef<Path>) -> Result<(), Error> {
    let yaml = yaml.as_ref();
    let stem = yaml
        .file_stem()
        .map_or_else(|| "map".to_owned(), |s| s.to_string_lossy().into_owned());
    let image_name = format!("{stem}.pgm");
    let image_path = yaml.parent().unwrap_or(Path::new(".")).join(&image_name);
    let mut pgm = format!("P5\n{} {}\n255\n", grid.width(), grid.height()).into_bytes();
    pgm.extend(grid.cells().iter().map(|c| match c {
        Cell::Free => 254u8,
        Cell::Occupied => 0,
        Cell::Unknown => 205,
    }));
    std::fs::write(&image_path, pgm).map_err(|e| Error::io(&image_path, e))?;
    let o = grid.origin();
    let text = format!(
        "image: {image_name}\nresolution: {:?}\norigin: [{:?}, {:?}, 0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n",
        grid.resolution(),
        o.x,
        o.y
    );
    std::fs::write(yaml, text).map_err(|e| Error::io(yaml, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<MapMetadata, Error> {
        parse_metadata(text, Path::new("m.yaml"))
    }

    #[test]
    fn full_description_parses() {
        let m = parse(
            "image: a.png\nresolution: 0.05\norigin: [1, -2.5, 0.0]\nnegate: 1\noccupied_thresh: 0.7\nfree_thresh: 0.1\nmode: raw\n",
        )
        .unwrap();
        assert_eq!(m.image, PathBuf::from("a.png"));
        assert_eq!(m.origin, Point2::new(1.0, -2.5));
        assert!(m.negate);
        assert_eq!(m.mode, Mode::Raw);
        assert_eq!((m.occupied_thresh, m.free_thresh), (0.7, 0.1));
    }

    #[test]
    fn bad_fields_are_named() {
        let cases = [
            ("resolution: 0.05\n", "image"),
            ("image: a.png\n", "resolution"),
            ("image: a.png\nresolution: 0\n", "resolution"),
            ("image: a.png\nresolution: -1\n", "resolution"),
            (
                "image: a.png\nresolution: 1\nfree_thresh: 0.8\n",
                "free_thresh",
            ),
            (
                "image: a.png\nresolution: 1\noccupied_thresh: 1.5\n",
                "occupied_thresh",
            ),
            ("image: a.png\nresolution: 1\nmode: fancy\n", "mode"),
            ("image: a.png\nresolution: 1\norigin: [1, 2]\n", "origin"),
            ("image: a.png\nresolution: 1\nnegate: 3\n", "negate"),
        ];
        for (text, field) in cases {
            let e = parse(text).unwrap_err();
            let msg = e.to_string();
            assert!(
                msg.contains(field) && msg.contains("m.yaml"),
                "{text:?}: {msg}"
            );
        }
        assert!(matches!(parse("[1, 2"), Err(Error::Yaml { .. })));
        assert!(matches!(parse("- 1\n- 2\n"), Err(Error::Yaml { .. })));
    }

    #[test]
    fn thresholds_classify_as_map_server_does() {
        let mut m = MapMetadata::new("x.png", 0.05);
        m.free_thresh = 0.0197;
        let cells = classify(&[255, 250, 249, 205, 0], &m);
        assert_eq!(
            cells,
            vec![
                Cell::Free,
                Cell::Free,
                Cell::Unknown,
                Cell::Unknown,
                Cell::Occupied
            ]
        );
        m.negate = true;
        assert_eq!(classify(&[0, 255], &m), vec![Cell::Free, Cell::Occupied]);
        m.mode = Mode::Raw;
        m.negate = false;
        assert_eq!(
            classify(&[0, 100, 101], &m),
            vec![Cell::Free, Cell::Occupied, Cell::Unknown]
        );
    }

    #[test]
    fn image_limit_is_enforced() {
        let pgm = b"P5\n4 4\n255\n0000000000000000".to_vec();
        let opts = LoadOptions::default().with_max_pixels(15);
        assert!(matches!(
            decode_grey(&pgm, Path::new("i.pgm"), &opts),
            Err(Error::ImageTooLarge {
                width: 4,
                height: 4,
                ..
            })
        ));
        let (w, h, g) = decode_grey(&pgm, Path::new("i.pgm"), &LoadOptions::default()).unwrap();
        assert_eq!((w, h, g.len()), (4, 4, 16));
    }

    #[test]
    fn missing_image_file_names_the_yaml_field() {
        let dir = std::env::temp_dir().join(format!("sweep-map-missing-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let yaml = dir.join("m.yaml");
        std::fs::write(&yaml, "image: nothing.pgm\nresolution: 0.05\n").unwrap();
        let e = load_ros_map(&yaml).unwrap_err().to_string();
        assert!(e.contains("image") && e.contains("nothing.pgm"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
