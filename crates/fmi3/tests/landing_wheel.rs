//! The FMI 3.0 C API of LandingWheel, in process (`common`).
mod common;

fmi3_tests!(landing_wheel::LandingWheel);
