//! Where an FMU keeps the binary of each platform: the folders under
//! `binaries/` of FMI 2.0 ([`Platform`]) and FMI 3.0 ([`Platform3`]), and the
//! platform this importer runs on. The packaging writes the binaries by the
//! same table.

/// An FMI 2.0 platform: its folder under `binaries/` and how a cdylib is
/// named there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platform {
    Linux64,
    Win64,
    Darwin64,
}

impl Platform {
    pub const ALL: [Platform; 3] = [Platform::Linux64, Platform::Win64, Platform::Darwin64];

    /// The platform this importer runs on. FMI 2.0 names no aarch64 Linux
    /// folder; fmpy on aarch64 loads linux64 too (the aarch64 tracer of
    /// scripts/aarch64-trace reads a test-only FMU laid out so).
    pub const HOST: Platform = if cfg!(target_os = "macos") {
        Platform::Darwin64
    } else if cfg!(windows) {
        Platform::Win64
    } else {
        Platform::Linux64
    };

    /// The folder name under `binaries/`.
    pub fn folder(self) -> &'static str {
        match self {
            Platform::Linux64 => "linux64",
            Platform::Win64 => "win64",
            Platform::Darwin64 => "darwin64",
        }
    }

    pub fn from_folder(name: &str) -> Option<Platform> {
        Platform::ALL.into_iter().find(|p| p.folder() == name)
    }

    /// The platform of a Rust target triple (x86_64-unknown-linux-gnu, ...).
    pub fn of_target(triple: &str) -> Option<Platform> {
        let arch = triple.split('-').next().unwrap_or("");
        if triple.contains("-linux-") && arch == "x86_64" {
            Some(Platform::Linux64)
        } else if triple.contains("-windows-") && arch == "x86_64" {
            Some(Platform::Win64)
        } else if triple.contains("-apple-darwin") {
            Some(Platform::Darwin64)
        } else {
            None
        }
    }

    pub fn extension(self) -> &'static str {
        match self {
            Platform::Linux64 => "so",
            Platform::Win64 => "dll",
            Platform::Darwin64 => "dylib",
        }
    }

    /// The file cargo writes for the cdylib `library`.
    pub fn cargo_file(self, library: &str) -> String {
        let prefix = if self == Platform::Win64 { "" } else { "lib" };
        format!("{prefix}{library}.{}", self.extension())
    }

    /// The path of an FMU's binary inside the archive.
    pub fn binary_entry(self, model_identifier: &str) -> String {
        format!(
            "binaries/{}/{model_identifier}.{}",
            self.folder(),
            self.extension()
        )
    }
}

/// An FMI 3.0 platform: its folder `binaries/<arch>-<sys>` (one architecture
/// each, no universal binary) and how a cdylib is named there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Platform3 {
    X86_64Linux,
    Aarch64Linux,
    X86_64Windows,
    X86_64Darwin,
    Aarch64Darwin,
}

impl Platform3 {
    pub const ALL: [Platform3; 5] = [
        Platform3::X86_64Linux,
        Platform3::Aarch64Linux,
        Platform3::X86_64Windows,
        Platform3::X86_64Darwin,
        Platform3::Aarch64Darwin,
    ];

    /// The platform this importer runs on.
    pub const HOST: Platform3 = if cfg!(all(target_os = "macos", target_arch = "aarch64")) {
        Platform3::Aarch64Darwin
    } else if cfg!(target_os = "macos") {
        Platform3::X86_64Darwin
    } else if cfg!(windows) {
        Platform3::X86_64Windows
    } else if cfg!(target_arch = "aarch64") {
        Platform3::Aarch64Linux
    } else {
        Platform3::X86_64Linux
    };

    /// The folder name under `binaries/`.
    pub fn folder(self) -> &'static str {
        match self {
            Platform3::X86_64Linux => "x86_64-linux",
            Platform3::Aarch64Linux => "aarch64-linux",
            Platform3::X86_64Windows => "x86_64-windows",
            Platform3::X86_64Darwin => "x86_64-darwin",
            Platform3::Aarch64Darwin => "aarch64-darwin",
        }
    }

    pub fn from_folder(name: &str) -> Option<Platform3> {
        Platform3::ALL.into_iter().find(|p| p.folder() == name)
    }

    /// The Rust target scripts/dist builds it with (cargo-zigbuild's glibc
    /// suffix, `.2.17`, is not part of the triple).
    pub fn target(self) -> &'static str {
        match self {
            Platform3::X86_64Linux => "x86_64-unknown-linux-gnu",
            Platform3::Aarch64Linux => "aarch64-unknown-linux-gnu",
            Platform3::X86_64Windows => "x86_64-pc-windows-gnu",
            Platform3::X86_64Darwin => "x86_64-apple-darwin",
            Platform3::Aarch64Darwin => "aarch64-apple-darwin",
        }
    }

    /// The platform of a Rust target triple.
    pub fn of_target(triple: &str) -> Option<Platform3> {
        let triple = triple.split('.').next().unwrap_or(triple);
        Platform3::ALL.into_iter().find(|p| p.target() == triple)
    }

    pub fn extension(self) -> &'static str {
        match self {
            Platform3::X86_64Linux | Platform3::Aarch64Linux => "so",
            Platform3::X86_64Windows => "dll",
            Platform3::X86_64Darwin | Platform3::Aarch64Darwin => "dylib",
        }
    }

    /// The file cargo writes for the cdylib `library`.
    pub fn cargo_file(self, library: &str) -> String {
        let prefix = if self == Platform3::X86_64Windows {
            ""
        } else {
            "lib"
        };
        format!("{prefix}{library}.{}", self.extension())
    }

    /// The path of an FMU's binary inside the archive.
    pub fn binary_entry(self, model_identifier: &str) -> String {
        format!(
            "binaries/{}/{model_identifier}.{}",
            self.folder(),
            self.extension()
        )
    }
}
