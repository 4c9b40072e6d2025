// The 3D view of IACA Studio: background, terrain (lit, altitude ramp, pheromone
// heatmap, blocked tint), flat markers, screen-space wide lines, translucent cylinders.
//
// Positions arrive in km; z is multiplied by the vertical exaggeration here.
// Colours are computed in linear space and written gamma-encoded (sRGB curve)
// into an Rgba8Unorm target, as egui expects.

struct Globals {
    view_proj: mat4x4<f32>,
    eye: vec4<f32>,        // render space
    light_dir: vec4<f32>,  // unit vector towards the sun
    scene: vec4<f32>,      // exaggeration, ceiling km, clearance km, base km
    grid: vec4<f32>,       // nx, ny, pitch x km, pitch y km
    flags: vec4<f32>,      // heatmap on, blocked on, line scale (px per reference px), 0
    viewport: vec4<f32>,   // width, height, 1/width, 1/height (pixels)
};

@group(0) @binding(0) var<uniform> g: Globals;
@group(0) @binding(1) var node_tex: texture_2d<f32>;
@group(0) @binding(2) var node_sampler: sampler;

fn to_render(p_km: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(p_km.xy, p_km.z * g.scene.x);
}

// ---------------------------------------------------------------- background

struct BgOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_background(@builtin(vertex_index) i: u32) -> BgOut {
    let xy = fullscreen_xy(i);
    var o: BgOut;
    o.pos = vec4<f32>(xy, 1.0, 1.0);
    o.uv = fullscreen_uv(xy);
    return o;
}

@fragment
fn fs_background(in: BgOut) -> @location(0) vec4<f32> {
    let top = vec3<f32>(0.155, 0.175, 0.215);
    let bottom = vec3<f32>(0.045, 0.05, 0.062);
    var c = mix(top, bottom, smoothstep(0.0, 1.0, in.uv.y));
    let d = length(in.uv - vec2<f32>(0.5, 0.45));
    c = c * (1.0 - 0.25 * smoothstep(0.35, 0.9, d));
    return vec4<f32>(c, 1.0);
}

// ---------------------------------------------------------------- terrain

struct TerrainOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) km: vec3<f32>,
    @location(1) grad: vec2<f32>,
};

@vertex
fn vs_terrain(@location(0) pos: vec3<f32>, @location(1) grad: vec2<f32>) -> TerrainOut {
    var o: TerrainOut;
    o.pos = g.view_proj * vec4<f32>(to_render(pos), 1.0);
    o.km = pos;
    o.grad = grad;
    return o;
}

// Altitude ramp (sRGB stops), h = 0 at the base, 1 at the ceiling.
fn terrain_albedo(h: f32) -> vec3<f32> {
    let c0 = vec3<f32>(0.30, 0.46, 0.24);  // lowland green
    let c1 = vec3<f32>(0.46, 0.52, 0.28);  // olive
    let c2 = vec3<f32>(0.52, 0.42, 0.29);  // brown
    let c3 = vec3<f32>(0.55, 0.53, 0.51);  // rock grey
    let c4 = vec3<f32>(0.95, 0.96, 0.98);  // snow
    var c = mix(c0, c1, smoothstep(0.0, 0.25, h));
    c = mix(c, c2, smoothstep(0.25, 0.5, h));
    c = mix(c, c3, smoothstep(0.5, 0.75, h));
    c = mix(c, c4, smoothstep(0.78, 1.0, h));
    return linear_from_gamma(c);
}

// Inferno colormap (polynomial fit, sRGB output), t in 0..1.
fn inferno(t_in: f32) -> vec3<f32> {
    let t = clamp(t_in, 0.0, 1.0);
    let c0 = vec3<f32>(0.0002189403691192265, 0.001651004631001012, -0.01948089843709184);
    let c1 = vec3<f32>(0.1065134194856116, 0.5639564367884091, 3.932712388889277);
    let c2 = vec3<f32>(11.60249308247187, -3.972853965665698, -15.9423941062914);
    let c3 = vec3<f32>(-41.70399613139459, 17.43639888205313, 44.35414519872813);
    let c4 = vec3<f32>(77.162935699427, -33.40235894210092, -81.80730925738993);
    let c5 = vec3<f32>(-71.31942824499214, 32.62606426397723, 73.20951985803202);
    let c6 = vec3<f32>(25.13112622477341, -12.24266895238567, -23.07032500287172);
    let c = c0 + t * (c1 + t * (c2 + t * (c3 + t * (c4 + t * (c5 + t * c6)))));
    return clamp(c, vec3<f32>(0.0), vec3<f32>(1.0));
}

// Opacity of the heat colour at intensity v over the terrain (iaca_render::heat::weight).
fn heat_weight(v: f32) -> f32 {
    return clamp(v / 0.5, 0.0, 1.0) * 0.9;
}

// 1 on a line of the family value = k·period, anti-aliased by the screen derivative.
fn iso_line(value: f32, period: f32, width_px: f32) -> f32 {
    let v = value / period;
    let d = abs(fract(v + 0.5) - 0.5);
    let w = max(fwidth(v), 1e-5);
    return 1.0 - smoothstep(0.0, w * width_px, d);
}

@fragment
fn fs_terrain(in: TerrainOut) -> @location(0) vec4<f32> {
    let e = g.scene.x;
    let ceiling = g.scene.y;
    let clearance = g.scene.z;
    let base = g.scene.w;
    let n = normalize(vec3<f32>(-e * in.grad.x, -e * in.grad.y, 1.0));
    let l = g.light_dir.xyz;
    let diffuse = max(dot(n, l), 0.0);
    let sky = 0.5 + 0.5 * n.z;
    let light = 0.24 * sky + 0.9 * diffuse;

    let h = (in.km.z - base) / max(ceiling - base, 1e-3);
    var albedo = terrain_albedo(h);

    // Planning-grid coordinates: texel (i, j) holds node (i, j).
    let uv = (in.km.xy / g.grid.zw + vec2<f32>(0.5)) / g.grid.xy;
    let node = textureSampleLevel(node_tex, node_sampler, uv, 0.0);

    // Relief lines: thin contours every 250 m, stronger every 1 km; a 10 km ground grid.
    let contour = iso_line(in.km.z, 0.25, 0.8) * 0.10 + iso_line(in.km.z, 1.0, 1.1) * 0.16;
    albedo = albedo * (1.0 - contour * smoothstep(0.0, 0.02, in.km.z - base));
    let grid_line = max(iso_line(in.km.x, 10.0, 0.9), iso_line(in.km.y, 10.0, 0.9));
    albedo = mix(albedo, vec3<f32>(0.9, 0.92, 1.0), grid_line * 0.10);

    var c = albedo * light;

    if (g.flags.x > 0.5) {
        // A soft glow: a binomial (1 2 1)² blur of the bilinearly sampled τ, one texel apart.
        // Both it and the node's own τ peak on the node, so their maximum has a single peak
        // (a max over offset samples drew a ring, i.e. double lines along a strong trail).
        // The glow, raised 1.6× so that a thin trail reads, never exceeds the richest
        // sample around: a uniform field keeps its own colour.
        let texel = 1.0 / g.grid.xy;
        var glow = 0.0;
        var richest = 0.0;
        for (var dy = -1; dy <= 1; dy = dy + 1) {
            for (var dx = -1; dx <= 1; dx = dx + 1) {
                let w = f32((2 - abs(dx)) * (2 - abs(dy))) / 16.0;
                let o = vec2<f32>(f32(dx), f32(dy)) * texel;
                let s = textureSampleLevel(node_tex, node_sampler, uv + o, 0.0).r;
                glow = glow + w * s;
                richest = max(richest, s);
            }
        }
        // The texel holds the node's heat intensity on the run's fixed log scale of τ;
        // colour and opacity as in iaca_render::heat.
        let v = min(max(node.r, min(1.6 * glow, richest)), 1.0);
        let wgt = heat_weight(v);
        let heat = linear_from_gamma(inferno(0.1 + 0.9 * v));
        c = mix(c, heat * (0.55 + 0.6 * diffuse), wgt);
    }

    if (g.flags.y > 0.5) {
        let blocked = smoothstep(0.4, 0.6, node.g);
        let stripes = step(0.5, fract((in.km.x + in.km.y) / (2.0 * max(g.grid.z, 1e-3))));
        let red = vec3<f32>(0.80, 0.05, 0.04) * (0.45 + 0.75 * diffuse);
        c = mix(c, red, blocked * (0.42 + 0.18 * stripes));
        // Terrain whose flight altitude is above the ceiling: a solid red cap.
        let above = smoothstep(-0.01, 0.01, in.km.z + clearance - ceiling);
        let cap = vec3<f32>(0.85, 0.10, 0.08) * (0.45 + 0.8 * diffuse);
        c = mix(c, cap, above * 0.85);
        c = c * (1.0 - 0.6 * iso_line(in.km.z + clearance - ceiling, 1000.0, 1.5));
    }

    // A little aerial perspective.
    let dist = length(to_render(in.km) - g.eye.xyz);
    let fog = 1.0 - exp(-dist * 0.0012);
    c = mix(c, vec3<f32>(0.06, 0.07, 0.09), fog * 0.5);
    return vec4<f32>(gamma_from_linear(c), 1.0);
}

// ---------------------------------------------------------------- flat (markers)

struct FlatOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) color: vec4<f32>,
};

@vertex
fn vs_flat(
    @location(0) anchor: vec3<f32>,
    @location(1) offset: vec3<f32>,
    @location(2) color: vec4<f32>,
) -> FlatOut {
    var o: FlatOut;
    o.pos = g.view_proj * vec4<f32>(to_render(anchor) + offset, 1.0);
    o.color = color;
    return o;
}

@fragment
fn fs_flat(in: FlatOut) -> @location(0) vec4<f32> {
    return in.color; // already sRGB: flat and unlit, so tests can find it
}

// ---------------------------------------------------------------- wide lines

struct LineOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) color: vec4<f32>,
    @location(1) dist: f32,
    @location(2) dash: f32,
};

@vertex
fn vs_line(
    @location(0) a: vec4<f32>,
    @location(1) b: vec4<f32>,
    @location(2) params: vec4<f32>,
    @location(3) color: vec4<f32>,
) -> LineOut {
    let ca = g.view_proj * vec4<f32>(to_render(a.xyz), 1.0);
    let cb = g.view_proj * vec4<f32>(to_render(b.xyz), 1.0);
    let half_vp = 0.5 * g.viewport.xy;
    let sa = ca.xy / max(ca.w, 1e-4) * half_vp;
    let sb = cb.xy / max(cb.w, 1e-4) * half_vp;
    var d = sb - sa;
    let len = length(d);
    if (len < 1e-4) {
        d = vec2<f32>(1.0, 0.0);
    } else {
        d = d / len;
    }
    let nrm = vec2<f32>(-d.y, d.x);
    let end = params.x;
    let width = params.z * g.flags.z;
    var clip = select(ca, cb, end > 0.5);
    let off_px = nrm * params.y * 0.5 * width + d * (end * 2.0 - 1.0) * 0.5 * width;
    clip = vec4<f32>(clip.xy + off_px / half_vp * clip.w, clip.zw);
    var o: LineOut;
    o.pos = clip;
    o.color = color;
    o.dist = a.w;
    o.dash = b.w;
    return o;
}

@fragment
fn fs_line(in: LineOut) -> @location(0) vec4<f32> {
    if (in.dash > 0.0 && fract(in.dist / in.dash) > 0.55) {
        discard;
    }
    return in.color;
}

// ---------------------------------------------------------------- cylinders

struct CylOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) world: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) v: f32,
};

@vertex
fn vs_cylinder(
    @location(0) pos: vec3<f32>,
    @location(1) normal: vec3<f32>,
    @location(2) v: f32,
) -> CylOut {
    var o: CylOut;
    let r = to_render(pos);
    o.pos = g.view_proj * vec4<f32>(r, 1.0);
    o.world = r;
    o.normal = normal;
    o.v = v;
    return o;
}

@fragment
fn fs_cylinder(in: CylOut, @builtin(front_facing) front: bool) -> @location(0) vec4<f32> {
    let view = normalize(g.eye.xyz - in.world);
    let n = normalize(in.normal);
    let facing = abs(dot(n, view));
    let base = vec3<f32>(0.30, 0.62, 1.0);
    var alpha: f32;
    var c: vec3<f32>;
    if (in.v > 1.5) {
        // top cap
        alpha = 0.30;
        c = base * 0.9 + vec3<f32>(0.05);
    } else {
        let rim = pow(1.0 - facing, 2.0);
        let band = smoothstep(0.96, 0.995, in.v);
        alpha = 0.13 + 0.42 * rim + 0.4 * band;
        let lit = 0.65 + 0.35 * max(dot(n, g.light_dir.xyz), 0.0);
        c = base * lit + vec3<f32>(0.25) * band;
        if (!front) {
            alpha = alpha * 0.6;
            c = c * 0.75;
        }
    }
    return vec4<f32>(clamp(c, vec3<f32>(0.0), vec3<f32>(1.0)), clamp(alpha, 0.0, 0.85));
}
