//! File formats: recorded vibration (CSV, WAV, PHM 2009 layout) and CSV exports of results.

pub mod csv;
pub mod export;
pub mod frf;
pub mod matlab;
pub mod recording;
