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
        explanation: "The traveling plate moves with x, y, z and the rotation α only: its two side bars are taken to slide without turning and every pair of rods to form an ideal parallelogram. A real plate on ball joints can also roll about its central bar when the plate is centred on the plane y = 0; the model cannot show this roll (the symmetric Adept motion does not excite it).",
    },
    ModelLimit {
        title: "Rods",
        explanation: "Each pair of rods is modelled as one rod with mass on the pair's centre line: the mass spread evenly along it, plus the joint ring's mass at each end. The spin of a rod about its own axis is left out.",
    },
    ModelLimit {
        title: "Central bar mass is calibrated",
        explanation: "The paper does not give every mass. The central bar's 0.41 kg is chosen so that dynamic control stays inside the paper's ±5 N·m at a 0.84 s cycle, with little margin; other unpublished values (motor inertia, bar inertias) are stated assumptions.",
    },
    ModelLimit {
        title: "Payload",
        explanation: "By default the payload is a point mass at the tool that the dynamic controller's model knows exactly. It can be given its own inertia about the vertical, and the model can be left not knowing it; either way it stays rigid and centred on the tool.",
    },
    ModelLimit {
        title: "Ideal controller timing",
        explanation: "By default every ΔT the motor angles are read and the new command is applied at the same instant; the command can instead reach the drivers one sample late. There is no sensor noise and no quantisation.",
    },
    ModelLimit {
        title: "Friction",
        explanation: "Motor friction is off by default. Stiff friction (or a stiff servo) needs a shorter integration step: the simulation picks one by itself. A step set by hand (`h4 run --dt`) that is too long is refused, and the message gives the longest stable one.",
    },
    ModelLimit {
        title: "Singularities",
        explanation: "At α ≈ ±90° the plate meets the parallel singularity: there the motors can no longer hold the plate in every direction (the matrix A of A·dX/dt = B·dθ/dt cannot be inverted). Motor angles exist for a pose past it, but the robot would have to pass through the singularity to get there, so such targets are refused.",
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
