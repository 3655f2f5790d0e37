#pragma once

#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace semroad::sim {

/// The textures the world uses, drawn by code so they are exact and deterministic; `semroad
/// scenes` writes them to scenes/textures/ for people and other tools, and the glTF export
/// embeds them.
///   sign_circle      speed limit: white disc, red ring, "40"
///   sign_triangle    warning: yellow, black border, "!"
///   sign_rectangle   guide: blue, white border and arrow
///   sign_octagon     stop: red, white border, "STOP"
///   facade_residential, facade_office   one 12 m x 9 m tile of a building's wall
std::vector<std::string> TextureNames();

/// BGR 8-bit image of a texture; a CheckError for unknown names. Sign faces fill the bounding
/// box of their panel outline (sim/world/keypoints.h), v running down from its top.
cv::Mat MakeTexture(const std::string& name);

/// The texture of a sign panel shape ("circle", ...).
std::string SignTextureName(const std::string& shape);

/// Width and height in metres of one facade tile (the texture repeats along the wall).
inline constexpr double kFacadeTileWidthM = 12.0;
inline constexpr double kFacadeTileHeightM = 9.0;

/// PNG bytes of an image (deterministic for the same pixels).
std::string EncodePng(const cv::Mat& image);

}  // namespace semroad::sim
