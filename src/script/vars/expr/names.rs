//! The names a formula may use: constants, functions, atom vectors, thermo keywords.

/// Constants LAMMPS 2021 knows in formulas.
pub fn constant(word: &str) -> Option<f64> {
    Some(match word {
        "PI" => std::f64::consts::PI,
        // LAMMPS's num_ver for 29 Sep 2021.
        "version" => 20210929.0,
        "yes" | "on" | "true" => 1.0,
        "no" | "off" | "false" => 0.0,
        _ => return None,
    })
}

/// Math functions of LAMMPS 2021 (all are implemented).
pub const MATH_FUNCTIONS: &[&str] = &[
    "sqrt",
    "exp",
    "ln",
    "log",
    "abs",
    "sin",
    "cos",
    "tan",
    "asin",
    "acos",
    "atan",
    "atan2",
    "random",
    "normal",
    "ceil",
    "floor",
    "round",
    "ramp",
    "stagger",
    "logfreq",
    "logfreq2",
    "logfreq3",
    "stride",
    "stride2",
    "vdisplace",
    "swiggle",
    "cwiggle",
];

/// Group functions, resolved through [`EvalContext::group_function`].
pub const GROUP_FUNCTIONS: &[&str] = &[
    "count", "mass", "charge", "xcm", "vcm", "fcm", "bound", "gyration", "ke", "angmom", "torque",
    "inertia", "omega",
];

/// Special functions; `is_file` and `is_defined(variable,..)` are answered here, the rest
/// through [`EvalContext::special_function`].
pub const SPECIAL_FUNCTIONS: &[&str] = &[
    "sum",
    "min",
    "max",
    "ave",
    "trap",
    "slope",
    "gmask",
    "rmask",
    "grmask",
    "next",
    "is_active",
    "is_defined",
    "is_available",
    "is_file",
];

/// Atom vectors a formula may name (LAMMPS 2021 list).
pub const ATOM_VECTORS: &[&str] = &[
    "id", "mass", "type", "mol", "x", "y", "z", "vx", "vy", "vz", "fx", "fy", "fz", "q",
];

pub(super) const NO_BOX: &str = "Variable evaluation before simulation box is defined";

/// Thermo keywords of LAMMPS 2021 (resolved through [`EvalContext::thermo_keyword`]).
pub const THERMO_KEYWORDS: &[&str] = &[
    // The common ones first: "did you mean" prefers the earliest of equally near names.
    "temp",
    "press",
    "pe",
    "ke",
    "etotal",
    "vol",
    "step",
    "atoms",
    "time",
    "dt",
    "lx",
    "ly",
    "lz",
    "pxx",
    "pyy",
    "pzz",
    "pxy",
    "pxz",
    "pyz",
    "elapsed",
    "elaplong",
    "cpu",
    "tpcpu",
    "spcpu",
    "cpuremain",
    "part",
    "timeremain",
    "enthalpy",
    "evdwl",
    "ecoul",
    "epair",
    "ebond",
    "eangle",
    "edihed",
    "eimp",
    "emol",
    "elong",
    "etail",
    "density",
    "xlo",
    "xhi",
    "ylo",
    "yhi",
    "zlo",
    "zhi",
    "xy",
    "xz",
    "yz",
    "xlat",
    "ylat",
    "zlat",
    "bonds",
    "angles",
    "dihedrals",
    "impropers",
    "fmax",
    "fnorm",
    "nbuild",
    "ndanger",
    "cella",
    "cellb",
    "cellc",
    "cellalpha",
    "cellbeta",
    "cellgamma",
];
