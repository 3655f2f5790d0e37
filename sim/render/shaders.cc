#include "sim/render/shaders.h"

#include "sim/render/render_mesh.h"

namespace semroad::sim::shaders {

const char* const kNoiseFunctions = R"(
float Hash(vec3 p) {
  p = fract(p * 0.3183099 + vec3(0.71, 0.113, 0.419));
  p *= 17.0;
  return fract(p.x * p.y * p.z * (p.x + p.y + p.z));
}
float Noise(vec3 x) {
  vec3 i = floor(x);
  vec3 f = fract(x);
  f = f * f * (3.0 - 2.0 * f);
  return mix(mix(mix(Hash(i), Hash(i + vec3(1, 0, 0)), f.x),
                 mix(Hash(i + vec3(0, 1, 0)), Hash(i + vec3(1, 1, 0)), f.x), f.y),
             mix(mix(Hash(i + vec3(0, 0, 1)), Hash(i + vec3(1, 0, 1)), f.x),
                 mix(Hash(i + vec3(0, 1, 1)), Hash(i + vec3(1, 1, 1)), f.x), f.y), f.z);
}
)";

std::string SceneFragmentHeader(int group) {
  return std::string("#version 450 core\n") +
         (group == kFoliageGroup ? "" : "layout(early_fragment_tests) in;\n") + "#define GROUP " +
         std::to_string(group) + "\n" + kNoiseFunctions;
}

// Positions arrive relative to their chunk's origin; `rel` is relative to the camera's position,
// so that every float stays small. Procedural patterns use world coordinates (rel + camera).
const char* const kSceneVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in vec3 a_color;
layout(location = 4) in vec2 a_material_layer;
uniform mat4 u_clip_from_local;
uniform mat4 u_rel_from_local;
uniform mat4 u_shadow_from_rel;
out vec3 v_rel;
out vec3 v_normal;
out vec2 v_uv;
out vec3 v_color;
out vec4 v_shadow;
flat out int v_material;
flat out float v_layer;
void main() {
  vec4 rel = u_rel_from_local * vec4(a_position, 1.0);
  v_rel = rel.xyz;
  v_normal = mat3(u_rel_from_local) * a_normal;
  v_uv = a_uv;
  v_color = a_color;
  v_shadow = u_shadow_from_rel * rel;
  v_material = int(a_material_layer.x + 0.5);
  v_layer = a_material_layer.y;
  gl_Position = u_clip_from_local * vec4(a_position, 1.0);
}
)";

const char* const kSceneFragment = R"(
in vec3 v_rel;
in vec3 v_normal;
in vec2 v_uv;
in vec3 v_color;
in vec4 v_shadow;
flat in int v_material;
flat in float v_layer;
out vec4 o_radiance;

uniform sampler2DArray u_textures;
uniform sampler2DShadow u_shadow_map;
uniform int u_shadows;
uniform vec3 u_camera_world;
uniform vec3 u_sun_direction;
uniform vec3 u_sun_radiance;
uniform vec3 u_sky_zenith;
uniform vec3 u_sky_horizon;
uniform vec3 u_ambient_ground;
uniform vec3 u_fog_color;
uniform float u_fog_density;
uniform float u_snow;
uniform float u_wetness;
uniform float u_bare_trees;
uniform float u_autumn;
uniform float u_paint_wear;
uniform int u_lamps_on;
uniform int u_lamp_count;
uniform vec3 u_lamp_rel[24];
uniform vec3 u_headlight_rel[2];
uniform vec3 u_headlight_direction;
uniform int u_tinted;
uniform vec3 u_tint;

// Materials (sim/render/render_mesh.h).
const int kAsphalt = 0, kTerrain = 1, kPaintWhite = 2, kPaintYellow = 3, kMetal = 4,
          kSignBack = 5, kSignFace = 6, kFacade = 7, kRoof = 8, kTrunk = 9, kFoliage = 10,
          kConifer = 11, kFence = 12, kCarBody = 13, kCarGlass = 14, kLampHead = 15,
          kSignalHead = 16;

float Hash2(vec2 p) {
  p = fract(p * vec2(0.3183099, 0.3678794) + vec2(0.71, 0.113));
  p *= 17.0;
  return fract(p.x * p.y * (p.x + p.y));
}
// Value noise in 2D (4 hashes) for the ground, 3D (8 hashes) for crowns.
float Noise2(vec2 x) {
  vec2 i = floor(x);
  vec2 f = fract(x);
  f = f * f * (3.0 - 2.0 * f);
  return mix(mix(Hash2(i), Hash2(i + vec2(1, 0)), f.x), mix(Hash2(i + vec2(0, 1)), Hash2(i + vec2(1, 1)), f.x), f.y);
}
float Fbm2(vec2 x) {
  return 0.5 * Noise2(x) + 0.3 * Noise2(2.03 * x) + 0.2 * Noise2(4.01 * x);
}

vec3 AsphaltAlbedo(vec2 xy) {
  float grain = Hash2(floor(xy * 25.0)) - 0.5;  // 4 cm aggregate
  float stains = 0.6 * Noise2(xy * 0.35 + vec2(3.0)) + 0.4 * Noise2(xy * 1.3);
  float patch_ = step(0.72, Hash2(floor(xy / vec2(7.0, 4.0))));
  float a = 0.085 + 0.025 * grain + 0.05 * (stains - 0.5) + 0.012 * patch_;
  return vec3(a, a, a * 1.05);
}

void main() {
  vec3 world = v_rel + u_camera_world;
  vec3 n = normalize(v_normal);
  if (dot(n, v_rel) > 0.0) n = -n;  // two-sided: the normal faces the camera
  vec3 albedo = v_color;
  float specular = 0.0;  // share of mirror-like reflection
  float shininess = 16.0;
  bool snow_can_lie = true;

  // One program per group of materials (sim/render/render_mesh.h): llvmpipe runs every branch
  // of a shader under a mask, so each program carries only its own materials' code.
#if GROUP == 0
  albedo = AsphaltAlbedo(world.xy);
  specular = 0.02 + 0.25 * u_wetness;
  shininess = 40.0;
  snow_can_lie = false;
#elif GROUP == 1
  {
    // Worn paint shows the asphalt through it in blotches.
    float wear = (Fbm2(world.xy * 6.0 + vec2(11.0)) + 0.15 * Noise2(world.xy * 40.0)) / 1.15;
    float worn = u_paint_wear > 0.0
                     ? smoothstep(1.0 - u_paint_wear - 0.05, 1.0 - u_paint_wear + 0.05, wear)
                     : 0.0;
    albedo = mix(v_color, AsphaltAlbedo(world.xy), 0.85 * worn);
    albedo = mix(albedo, vec3(0.25, 0.24, 0.22), 0.2 * u_snow);  // winter grime
    specular = 0.03 + 0.2 * u_wetness;
    shininess = 30.0;
    snow_can_lie = false;
  }
#elif GROUP == 2
  {
    float v = Fbm2(world.xy * 0.25);
    vec3 summer = v_color * (0.7 + 0.6 * v) + vec3(0.02, 0.0, 0.0) * Noise2(world.xy * 3.0);
    vec3 autumn = vec3(0.22, 0.17, 0.07) * (0.7 + 0.6 * v);
    albedo = mix(summer, autumn, u_autumn);
  }
#elif GROUP == 5
  {
    float leaf = Noise(world * 2.7);
    // Bare crowns: most of the crown is gone, what remains are grey-brown branches.
    if (leaf > 1.0 - 0.8 * u_bare_trees) discard;
    float hue = Hash(floor(world * 0.2));
    vec3 autumn = mix(vec3(0.55, 0.20, 0.03), vec3(0.60, 0.42, 0.04), hue);
    albedo = mix(v_color * (0.7 + 0.6 * leaf), autumn, u_autumn);
    albedo = mix(albedo, vec3(0.12, 0.09, 0.07), u_bare_trees * (1.0 - u_autumn));
  }
#elif GROUP == 3
  albedo = texture(u_textures, vec3(v_uv, v_layer)).rgb;
  snow_can_lie = false;
  if (v_material == kSignFace) specular = 0.05;
#else
  if (v_material == kConifer) {
    albedo = v_color * (0.75 + 0.5 * Noise(world * 3.0));
  } else if (v_material == kCarBody) {
    if (u_tinted == 1) albedo = u_tint;
    specular = 0.15;
    shininess = 60.0;
  } else if (v_material == kCarGlass) {
    specular = 0.35;
    shininess = 80.0;
    snow_can_lie = false;
  } else if (v_material == kMetal) {
    specular = 0.08;
  }
#endif
  if (snow_can_lie && u_snow > 0.0) {
    float cover = u_snow * smoothstep(0.35, 0.75, n.z + 0.3 * (Noise2(world.xy * 1.7 + world.z) - 0.5));
    albedo = mix(albedo, vec3(0.82, 0.84, 0.88), cover);
  }
  if (u_wetness > 0.0 && v_material != kSignFace) albedo *= 1.0 - 0.35 * u_wetness;

  vec3 to_camera = normalize(-v_rel);
  // Sun, with shadows.
  float lit = 1.0;
  if (u_shadows == 1) {
    vec3 s = v_shadow.xyz / v_shadow.w * 0.5 + 0.5;
    if (all(greaterThan(s, vec3(0.0))) && all(lessThan(s, vec3(1.0)))) {
      lit = texture(u_shadow_map, vec3(s.xy, s.z - 0.0015));
    }
  }
  float sun_cos = max(dot(n, u_sun_direction), 0.0);
  vec3 radiance = albedo * u_sun_radiance * sun_cos * lit;
  vec3 h = normalize(u_sun_direction + to_camera);
  radiance += specular * u_sun_radiance * pow(max(dot(n, h), 0.0), shininess) * lit * 4.0;
  // Sky light from above, bounced light from below.
  vec3 sky = 0.5 * (u_sky_zenith + u_sky_horizon);
  radiance += albedo * mix(u_ambient_ground * 0.5, sky, 0.5 + 0.5 * n.z) * 0.9;
  // Mirror reflection of the sky on wet and shiny surfaces (Schlick's Fresnel).
  vec3 r = reflect(-to_camera, n);
  float fresnel = specular * (0.1 + 0.9 * pow(1.0 - max(dot(n, to_camera), 0.0), 5.0));
  radiance += fresnel * mix(u_sky_horizon, u_sky_zenith, clamp(r.z, 0.0, 1.0));

  if (u_lamps_on == 1) {
    // Street lamps shine down in a wide cone; headlights forward in a narrow one.
    for (int i = 0; i < u_lamp_count; ++i) {
      vec3 l = u_lamp_rel[i] - v_rel;
      float d2 = dot(l, l);
      vec3 ld = l * inversesqrt(d2);
      float cone = smoothstep(0.2, 0.6, ld.z);
      radiance += albedo * vec3(1.0, 0.78, 0.5) * 55.0 * cone * max(dot(n, ld), 0.0) / (d2 + 1.0);
    }
    for (int i = 0; i < 2; ++i) {
      vec3 l = u_headlight_rel[i] - v_rel;
      float d2 = dot(l, l);
      vec3 ld = l * inversesqrt(d2);
      // Low beams: a cone with a dim near field.
      float cone = smoothstep(0.90, 0.97, dot(-ld, u_headlight_direction)) * smoothstep(2.0, 12.0, d2);
      float retro = v_material == kSignFace || v_material == kPaintWhite ||
                    v_material == kPaintYellow ? 3.0 : 1.0;
      radiance += albedo * vec3(0.95, 0.95, 1.0) * 60.0 * retro * cone *
                  max(dot(n, ld), 0.0) / (d2 + 1.0);
    }
    if (v_material == kLampHead && n.z < -0.5) radiance += vec3(6.0, 4.8, 3.2);
  }

  float distance = length(v_rel);
  float fog = exp(-u_fog_density * distance);
  o_radiance = vec4(mix(u_fog_color, radiance, fog), 1.0);
}
)";

const char* const kShadowVertex = R"(#version 450 core
layout(location = 0) in vec3 a_position;
uniform mat4 u_clip_from_local;
void main() { gl_Position = u_clip_from_local * vec4(a_position, 1.0); }
)";

const char* const kShadowFragment = R"(#version 450 core
void main() {}
)";

// A full-screen triangle; each pixel's ray from the pinhole intrinsics of the render.
const char* const kSkyVertex = R"(#version 450 core
out vec2 v_ndc;
void main() {
  vec2 p = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2)) * 2.0 - 1.0;
  v_ndc = p;
  gl_Position = vec4(p, 1.0, 1.0);  // at the far plane: drawn last, where nothing else is
}
)";

const char* const kSkyFragment = R"(
in vec2 v_ndc;
out vec4 o_radiance;
uniform mat3 u_world_from_cam;
uniform vec4 u_inverse_intrinsics;  // (W / 2fx, H / 2fy, offset x, offset y) of the NDC
uniform vec3 u_sun_direction;
uniform vec3 u_sun_radiance;
uniform vec3 u_sky_zenith;
uniform vec3 u_sky_horizon;
uniform vec3 u_ambient_ground;
uniform float u_cloud_cover;
void main() {
  // Camera frame: x right, y down, z forward; NDC y points up.
  vec3 ray_cam = vec3((v_ndc.x - u_inverse_intrinsics.z) * u_inverse_intrinsics.x,
                      -(v_ndc.y - u_inverse_intrinsics.w) * u_inverse_intrinsics.y, 1.0);
  vec3 d = normalize(u_world_from_cam * ray_cam);
  vec3 c = mix(u_sky_horizon, u_sky_zenith, pow(clamp(d.z, 0.0, 1.0), 0.6));
  if (d.z < 0.0) c = mix(u_sky_horizon, u_ambient_ground * 0.3, clamp(-d.z * 4.0, 0.0, 1.0));
  // Clouds: a noise layer on a plane high above.
  if (d.z > 0.01) {
    vec2 uv = d.xy / d.z;
    float cloud = smoothstep(0.45, 0.8, 0.6 * Noise(vec3(uv * 2.0, 0.5)) +
                                            0.4 * Noise(vec3(uv * 5.0, 1.5)) + 0.3 * u_cloud_cover);
    c = mix(c, u_sky_horizon * 1.15, cloud * 0.8);  // lit by the sky
  }
  float sun = dot(d, u_sun_direction);
  c += u_sun_radiance * (smoothstep(0.9995, 0.9998, sun) * 30.0 + pow(max(sun, 0.0), 200.0) * 0.6);
  o_radiance = vec4(c, 1.0);
}
)";

}  // namespace semroad::sim::shaders
