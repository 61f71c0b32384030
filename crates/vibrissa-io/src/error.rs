//! Errors of the file layer: each names the file and what is wrong with it.

use std::path::PathBuf;

/// A failure to read or write a file.
#[derive(Debug, thiserror::Error)]
pub enum IoError {
    /// The operating system refused (missing file, permission, full disk).
    #[error("{path}: {source}")]
    Os {
        /// The file.
        path: PathBuf,
        /// The underlying error.
        source: std::io::Error,
    },
    /// The file exists but its content is not what was expected.
    #[error("{path}: {detail}")]
    Format {
        /// The file.
        path: PathBuf,
        /// What is wrong, in words.
        detail: String,
    },
    /// A recording's header (Photron `.cih`/`.cihx`, StreamPix `.seq`) cannot be read: the
    /// [`HeaderError`](crate::video::HeaderError) says which field and why.
    #[error("{path}: {source}")]
    Header {
        /// The header's file (the `.cih`/`.cihx`, or the `.seq`).
        path: PathBuf,
        /// What is wrong with it.
        source: crate::video::HeaderError,
    },
    /// A value in the file (or a derived parameter) is out of range.
    #[error("{path}: {source}")]
    Invalid {
        /// The file.
        path: PathBuf,
        /// The library's description of the bad value.
        source: vibrissa::Error,
    },
    /// The extension does not name a supported format.
    #[error("{path}: unsupported file type, expected {expected}")]
    Extension {
        /// The file.
        path: PathBuf,
        /// The supported extensions.
        expected: &'static str,
    },
    /// The file needs FFmpeg (`ffmpeg` or `ffprobe`), which could not be run.
    #[error(
        "{path}: needs FFmpeg, but {program} could not be run ({reason}). Install FFmpeg \
         (Debian/Ubuntu: sudo apt-get install ffmpeg; macOS: brew install ffmpeg; conda: conda \
         install -c conda-forge ffmpeg; others: https://ffmpeg.org/download.html), or set \
         VIBRISSA_FFMPEG to the ffmpeg program (ffprobe beside it, or VIBRISSA_FFPROBE)"
    )]
    FfmpegMissing {
        /// The video to read or write.
        path: PathBuf,
        /// The program that was looked for (`ffprobe`, or the path given by an environment variable).
        program: String,
        /// Why it could not be run (not found, not executable).
        reason: String,
    },
}

impl IoError {
    /// True when the problem is the user's input (a malformed or out-of-range file, a bad file name),
    /// which the CLI reports with exit status 2.
    pub fn is_invalid_input(&self) -> bool {
        match self {
            // The path the user gave: missing, a folder where a file is wanted (or the reverse),
            // or not readable or writable by them. Other failures (a full disk) are the machine's.
            IoError::Os { source, .. } => matches!(
                source.kind(),
                std::io::ErrorKind::NotFound
                    | std::io::ErrorKind::PermissionDenied
                    | std::io::ErrorKind::IsADirectory
                    | std::io::ErrorKind::NotADirectory
            ),
            IoError::Format { .. }
            | IoError::Header { .. }
            | IoError::Invalid { .. }
            | IoError::Extension { .. }
            | IoError::FfmpegMissing { .. } => true,
        }
    }

    pub(crate) fn os(path: &std::path::Path, source: std::io::Error) -> Self {
        IoError::Os {
            path: path.to_path_buf(),
            source,
        }
    }
}
