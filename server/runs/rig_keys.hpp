#pragma once
// The rigs' stored keys as the rig port checks them: read from the store at each
// handshake (a handshake is rare; a secret issued a moment ago counts at once).
#include "server/runs/ingest_session.hpp"
#include "server/store/store_fwd.hpp"

namespace rotary::runs {

class StoredRigKeys final : public RigKeys {
 public:
  explicit StoredRigKeys(store::Store& store) : store_(store) {}
  std::optional<acquisition::Digest> stored_key(const std::string& rig_id) override;

 private:
  store::Store& store_;
};

}  // namespace rotary::runs
