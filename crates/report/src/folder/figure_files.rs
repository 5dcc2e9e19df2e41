//! Writing a figure of `hexadob-plot` as `<stem>.svg` and `<stem>.png`.
//!
//! The plot crate renders in memory; this module owns the files: both images
//! are rendered before anything is written, and each file is written
//! atomically (temporary file in the same directory, then rename), so no
//! file is ever left half-written.

use super::atomic::write_atomic;
use hexadob_plot::{render_for_files, Figure, FigureError};
use std::path::{Path, PathBuf};

/// Why a figure could not be written.
#[derive(Debug, thiserror::Error)]
pub enum WriteFigureError {
    /// The figure could not be rendered (the message names the files).
    #[error(transparent)]
    Render(#[from] FigureError),
    /// Writing a file failed.
    #[error("{}: cannot write", path.display())]
    Io {
        /// The file that could not be written.
        path: PathBuf,
        /// The I/O error.
        #[source]
        error: std::io::Error,
    },
}

/// Writes `figure` to `<stem>.svg` and `<stem>.png` (the suffixes are
/// appended to `stem`, e.g. `out/fig3` → `out/fig3.svg`, `out/fig3.png`) and
/// returns the two paths, SVG first.
///
/// If writing the PNG fails, the SVG written just before stays (write into a
/// directory made with [`super::OutputDir`] for all-or-nothing output). The
/// directory must exist.
pub fn write_figure(figure: &Figure, stem: &Path) -> Result<Vec<PathBuf>, WriteFigureError> {
    if stem.file_name().is_none() {
        return Err(FigureError::Invalid {
            output: format!("{}.{{svg,png}}", stem.display()),
            figure: figure.title.clone(),
            reason: "the output path has no file name".into(),
        }
        .into());
    }
    let rendered = render_for_files(figure, &stem.display().to_string())?;
    let svg_path = with_suffix(stem, "svg");
    let png_path = with_suffix(stem, "png");
    for (path, bytes) in [
        (&svg_path, rendered.svg.as_bytes()),
        (&png_path, rendered.png.as_slice()),
    ] {
        write_atomic(path, bytes).map_err(|error| WriteFigureError::Io {
            path: path.clone(),
            error,
        })?;
    }
    Ok(vec![svg_path, png_path])
}

/// `stem` with `.ext` appended to its file name.
fn with_suffix(stem: &Path, ext: &str) -> PathBuf {
    let mut name = stem.file_name().unwrap_or_default().to_os_string();
    name.push(".");
    name.push(ext);
    stem.with_file_name(name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use hexadob_plot::{Color, LineStyle, Panel, Series};

    /// A one-panel figure of a decaying error (what the plot crate draws is
    /// its own tests' business; here only the files matter).
    fn sample_figure() -> Figure {
        let t: Vec<f64> = (0..500).map(|i| f64::from(i) * 0.01).collect();
        let err: Vec<f64> = t.iter().map(|t| (-t).exp()).collect();
        let mut figure = Figure::new(
            "Error",
            1,
            vec![
                Panel::new("Roll error", "time [s]", "e [deg]").with_series(Series::new(
                    "e",
                    t,
                    err,
                    LineStyle::solid(Color::Blue),
                )),
            ],
        );
        // Small, so the debug-build tests stay quick.
        (figure.width_px, figure.height_px) = (900, 360);
        figure
    }

    #[test]
    fn write_figure_writes_both_files_atomically() {
        let dir = tempfile::tempdir().unwrap();
        let stem = dir.path().join("fig.v2");
        let paths = write_figure(&sample_figure(), &stem).unwrap();
        assert_eq!(
            paths,
            vec![dir.path().join("fig.v2.svg"), dir.path().join("fig.v2.png")]
        );
        let svg = std::fs::read_to_string(&paths[0]).unwrap();
        assert!(svg.starts_with("<svg"));
        let png = std::fs::read(&paths[1]).unwrap();
        assert_eq!(&png[..4], b"\x89PNG");
        let mut names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        names.sort();
        assert_eq!(names, vec!["fig.v2.png", "fig.v2.svg"]);

        // Invalid data: nothing is written and the message names the files.
        let mut bad = sample_figure();
        bad.panels[0].series[0].x.push(1.0);
        let err = write_figure(&bad, &dir.path().join("bad")).unwrap_err();
        assert!(err.to_string().contains("bad.{svg,png}"), "{err}");
        assert!(!dir.path().join("bad.svg").exists());

        // Missing directory: an I/O error naming the file.
        let missing = dir.path().join("missing").join("fig");
        let err = write_figure(&sample_figure(), &missing).unwrap_err();
        assert!(matches!(err, WriteFigureError::Io { .. }));
        assert!(err.to_string().contains("missing"), "{err}");
    }
}
