// Shaded instanced solids and depth-tested lines for the 3D view.
// Kept to what WebGL2 can run: uniforms and vertex attributes only.

struct Frame {
    clip_from_base: mat4x4<f32>,
    eye: vec4<f32>,
    // Direction towards the key light, base frame, unit length.
    light_dir: vec4<f32>,
    // Linear RGB behind the scene (drawn only when the scene goes straight into egui's pass).
    background: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;

// Set when the colour target stores gamma-encoded values (not sRGB): the shading is linear.
override ENCODE_GAMMA: bool = false;

fn encoded(linear: vec3<f32>) -> vec3<f32> {
    if !ENCODE_GAMMA {
        return linear;
    }
    let cutoff = linear < vec3<f32>(0.0031308);
    let lower = linear * 12.92;
    let higher = 1.055 * pow(linear, vec3<f32>(1.0 / 2.4)) - 0.055;
    return select(higher, lower, cutoff);
}

struct SolidIn {
    @location(0) position: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) model_0: vec4<f32>,
    @location(3) model_1: vec4<f32>,
    @location(4) model_2: vec4<f32>,
    @location(5) model_3: vec4<f32>,
    @location(6) normal_0: vec4<f32>,
    @location(7) normal_1: vec4<f32>,
    @location(8) normal_2: vec4<f32>,
    @location(9) color: vec4<f32>,
};

struct SolidOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) color: vec4<f32>,
};

@vertex
fn vs_solid(v: SolidIn) -> SolidOut {
    let model = mat4x4<f32>(v.model_0, v.model_1, v.model_2, v.model_3);
    let normal_m = mat3x3<f32>(v.normal_0.xyz, v.normal_1.xyz, v.normal_2.xyz);
    let world = model * vec4<f32>(v.position, 1.0);
    var out: SolidOut;
    out.clip = frame.clip_from_base * world;
    out.world = world.xyz;
    out.normal = normal_m * v.normal;
    out.color = v.color;
    return out;
}

@fragment
fn fs_solid(in: SolidOut) -> @location(0) vec4<f32> {
    let n = normalize(in.normal);
    let to_eye = normalize(frame.eye.xyz - in.world);
    let key = frame.light_dir.xyz;
    // Hemisphere ambient (sky above, floor below), a key light and a soft headlight.
    let sky = mix(vec3<f32>(0.18, 0.17, 0.16), vec3<f32>(0.42, 0.45, 0.50), 0.5 + 0.5 * n.z);
    let diffuse = max(dot(n, key), 0.0) * 0.75 + max(dot(n, to_eye), 0.0) * 0.25;
    let half_v = normalize(key + to_eye);
    let specular = pow(max(dot(n, half_v), 0.0), 48.0) * 0.35;
    let base = in.color.rgb;
    let lit = base * (sky + vec3<f32>(diffuse)) + vec3<f32>(specular);
    return vec4<f32>(encoded(lit), 1.0);
}

struct LineIn {
    @location(0) position: vec3<f32>,
    @location(1) color: vec4<f32>,
};

struct LineOut {
    @builtin(position) clip: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_line(v: LineIn) -> LineOut {
    var out: LineOut;
    out.clip = frame.clip_from_base * vec4<f32>(v.position, 1.0);
    out.color = v.color;
    return out;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    // Premultiplied: encode the straight colour, then multiply again.
    let a = max(in.color.a, 1e-6);
    return vec4<f32>(encoded(in.color.rgb / a) * in.color.a, in.color.a);
}

// One triangle covering the viewport (the view's rect), at the far plane.
@vertex
fn vs_background(@builtin(vertex_index) index: u32) -> @builtin(position) vec4<f32> {
    let uv = vec2<f32>(f32((index << 1u) & 2u), f32(index & 2u));
    return vec4<f32>(uv.x * 2.0 - 1.0, 1.0 - uv.y * 2.0, 1.0, 1.0);
}

@fragment
fn fs_background() -> @location(0) vec4<f32> {
    return vec4<f32>(encoded(frame.background.rgb), 1.0);
}
