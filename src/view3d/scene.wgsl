// Shaded instanced solids and depth-tested lines for the 3D view.
// Kept to what WebGL2 can run: uniforms and vertex attributes only.

struct Frame {
    clip_from_base: mat4x4<f32>,
    eye: vec4<f32>,
    // Direction towards the key light, base frame, unit length.
    light_dir: vec4<f32>,
};

@group(0) @binding(0) var<uniform> frame: Frame;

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
    return vec4<f32>(lit, 1.0);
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
    return in.color;
}
