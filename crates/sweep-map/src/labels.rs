//! Label images: 16-bit grey PNGs of a map's size, 0 for no room and k for sector k.

use crate::error::Error;
use std::path::Path;

/// Writes `labels` (image order) as a 16-bit grey PNG.
///
/// # Errors
///
/// [`Error::SizeMismatch`] when `labels` is not `width × height`, [`Error::Image`] when
/// the file cannot be written.
pub fn write_label_image(
    path: impl AsRef<Path>,
    labels: &[u16],
    width: usize,
    height: usize,
) -> Result<(), Error> {
    let path = path.as_ref();
    if labels.len() != width * height {
        return Err(Error::SizeMismatch {
            what: "labels".into(),
            got: (labels.len(), 1),
            expected: (width, height),
        });
    }
    let img = image::ImageBuffer::<image::Luma<u16>, Vec<u16>>::from_raw(
        width as u32,
        height as u32,
        labels.to_vec(),
    )
    .ok_or_else(|| Error::parameter("labels", "do not fit the size"))?;
    img.save_with_format(path, image::ImageFormat::Png)
        .map_err(|source| Error::Image {
            path: path.to_owned(),
            source,
        })
}

/// Reads a label image (8- or 16-bit grey PNG or PGM) as `(width, height, labels)`.
///
/// # Errors
///
/// [`Error::Io`] or [`Error::Image`] when the file cannot be read or decoded,
/// [`Error::ImageTooLarge`] beyond the default pixel limit.
pub fn read_label_image(path: impl AsRef<Path>) -> Result<(usize, usize, Vec<u16>), Error> {
    let path = path.as_ref();
    let options = crate::LoadOptions::default();
    let bytes = crate::ros::read_limited(
        path,
        options.max_pixels.saturating_mul(8).saturating_add(1 << 16),
    )?;
    let err = |source| Error::Image {
        path: path.to_owned(),
        source,
    };
    let reader = image::ImageReader::new(std::io::Cursor::new(&bytes))
        .with_guessed_format()
        .map_err(|e| err(image::ImageError::IoError(e)))?;
    let (w, h) = reader.into_dimensions().map_err(err)?;
    if u64::from(w) * u64::from(h) > options.max_pixels {
        return Err(Error::ImageTooLarge {
            path: path.to_owned(),
            width: w.into(),
            height: h.into(),
            limit: options.max_pixels,
        });
    }
    let img = image::load_from_memory(&bytes).map_err(err)?;
    Ok((w as usize, h as usize, img.to_luma16().into_raw()))
}
