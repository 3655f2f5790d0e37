#include "sim/assets/scene_assets.h"

#include "core/common/file_io.h"
#include "sim/assets/textures.h"
#include "sim/world/gltf_export.h"
#include "sim/world/objects.h"

namespace semroad::sim {

Status WriteSceneAssets(const std::string& dir) {
  for (const std::string& name : TextureNames()) {
    if (Status s =
            WriteFileAtomic(dir + "/textures/" + name + ".png", EncodePng(MakeTexture(name)));
        !s.ok())
      return s;
  }
  World catalog;
  catalog.entities = ObjectCatalog();
  return WriteWorldGlb(catalog, dir + "/catalog.glb");
}

}  // namespace semroad::sim
