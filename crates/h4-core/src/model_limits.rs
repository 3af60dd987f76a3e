//! What the simulated H4 leaves out, in words a student understands: shown by the app's
//! "About the model", `h4 --help` and the README (h4-model.md, "Limits of the reduced model").

/// One simplification of the model and what it means for what is seen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ModelLimit {
    pub title: &'static str,
    pub explanation: &'static str,
}

/// The model's limits, most important first.
pub const MODEL_LIMITS: [ModelLimit; 7] = [
    ModelLimit {
        title: "Four coordinates for the plate",
        explanation: "The traveling plate moves with x, y, z and the rotation α only: its two lateral bars are taken to translate and every pair of rods to form an ideal parallelogram. A real plate on ball joints can also roll about the bar between D1 and D2 when it is on the plane y = 0; this roll mode is not in the model (the symmetric Adept motion does not excite it).",
    },
    ModelLimit {
        title: "Rods",
        explanation: "Each pair of rods is one massive rod on the pair's centre line (mass spread evenly, a ring at each end); the spin of a rod about its own axis is left out.",
    },
    ModelLimit {
        title: "Central bar mass is calibrated",
        explanation: "The paper does not give every mass. The central bar's 0.41 kg is chosen so that dynamic control stays inside the paper's ±5 N·m at a 0.84 s cycle, with little margin; other unpublished values (motor inertia, bar inertias) are stated assumptions.",
    },
    ModelLimit {
        title: "Payload",
        explanation: "The payload is a point mass at the tool, and the dynamic controller's model knows it exactly. A real payload is not known exactly and has its own inertia.",
    },
    ModelLimit {
        title: "Ideal controller timing",
        explanation: "Every ΔT the motor angles are read and the new command is applied at the same instant: no computation delay, no sensor noise, no quantisation.",
    },
    ModelLimit {
        title: "Friction",
        explanation: "Motor friction is off by default. When it is on, a stiff friction law needs a shorter integration step; settings the integrator cannot carry stably are refused with the longest stable step.",
    },
    ModelLimit {
        title: "Singularities",
        explanation: "At α ≈ ±90° the plate meets the parallel singularity (A loses rank). A pose past it has motor angles (IK answers), but the robot built in its usual assembly mode cannot get there without passing through it, so targets there are refused.",
    },
];

/// The limits as plain text, one paragraph each.
pub fn model_limits_text() -> String {
    MODEL_LIMITS
        .iter()
        .map(|l| format!("{}: {}", l.title, l.explanation))
        .collect::<Vec<_>>()
        .join("\n\n")
}
