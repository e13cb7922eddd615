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

/// Reads a label image (16-bit grey PNG or PGM; 8-bit grey values are labels as they
/// are) as `(width, height, labels)`.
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
    let (w, h) = crate::ros::image_dimensions(&bytes, path, options.max_pixels)?;
    let img = image::load_from_memory(&bytes).map_err(err)?;
    // 8-bit labels are taken as they are (not scaled to 16 bits).
    let labels = match img {
        image::DynamicImage::ImageLuma8(g) => g.into_raw().into_iter().map(u16::from).collect(),
        other => other.to_luma16().into_raw(),
    };
    Ok((w as usize, h as usize, labels))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_round_trip_in_16_and_8_bits() {
        let dir = std::env::temp_dir().join(format!("sweep-map-labels-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let labels = vec![0, 1, 2, 300, 65_535, 7];
        write_label_image(dir.join("l.png"), &labels, 3, 2).unwrap();
        assert_eq!(read_label_image(dir.join("l.png")).unwrap(), (3, 2, labels));
        image::GrayImage::from_raw(2, 1, vec![3, 250])
            .unwrap()
            .save(dir.join("g.png"))
            .unwrap();
        assert_eq!(
            read_label_image(dir.join("g.png")).unwrap(),
            (2, 1, vec![3, 250])
        );
        assert!(write_label_image(dir.join("x.png"), &[1, 2], 3, 2).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
