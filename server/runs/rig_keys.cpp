#include "server/runs/rig_keys.hpp"

#include "server/store/run_repository.hpp"
#include "server/store/store.hpp"

namespace rotary::runs {

std::optional<acquisition::Digest> StoredRigKeys::stored_key(const std::string& rig_id) {
  const auto hex = store_.read([&](store::Connection& c) { return store::rig_stored_key(c, rig_id); });
  return hex ? acquisition::digest_from_hex(*hex) : std::nullopt;
}

}  // namespace rotary::runs
