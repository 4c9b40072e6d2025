// Blit of a texture (the offscreen 3D view, a picture) into egui's render pass (a
// fullscreen triangle; egui has already set the viewport to the callback's rectangle).

struct BlitParams {
    // x = 1 when the egui target is an sRGB format (decode our gamma-encoded texels).
    flags: vec4<f32>,
    // The texture-coordinate window drawn over the viewport: min x, min y, max x, max y.
    uv: vec4<f32>,
};

@group(0) @binding(0) var src: texture_2d<f32>;
@group(0) @binding(1) var src_sampler: sampler;
@group(0) @binding(2) var<uniform> params: BlitParams;

struct Out {
    @builtin(position) pos: vec4<f32>,
    @location(0) uv: vec2<f32>,
};

@vertex
fn vs_main(@builtin(vertex_index) i: u32) -> Out {
    let xy = fullscreen_xy(i);
    var o: Out;
    o.pos = vec4<f32>(xy, 0.0, 1.0);
    o.uv = mix(params.uv.xy, params.uv.zw, fullscreen_uv(xy));
    return o;
}

@fragment
fn fs_main(in: Out) -> @location(0) vec4<f32> {
    let c = textureSample(src, src_sampler, in.uv);
    if (params.flags.x > 0.5) {
        return vec4<f32>(linear_from_gamma(c.rgb), 1.0);
    }
    return vec4<f32>(c.rgb, 1.0);
}
