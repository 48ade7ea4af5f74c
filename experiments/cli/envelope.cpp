// cmglab envelope --direction x,y,z [--array A] [--beta-deg B]
// The momentum envelope's radius along a direction (docs/singularity.md#envelope-radius) and a
// state on the envelope there.
#include "cli_util.hpp"
#include "cmglab/singularity/surfaces.hpp"
#include "commands.hpp"
#include "options.hpp"

namespace cmglab::cli {

namespace {
struct EnvelopeArgs {
  ArrayArgs array;
  std::vector<double> direction;
};

nlohmann::ordered_json Envelope(const EnvelopeArgs& a) {
  const Vec3 dir = ReadVec3("--direction", a.direction);
  if (dir.norm() == 0) throw UsageError("--direction: must not be the zero vector");
  const Array array = ReadArray(a.array);
  const EnvelopePoint p = EnvelopeRadius(array, dir);
  nlohmann::ordered_json j;
  j["radius"] = Num(p.radius);
  j["gamma"] = Vector(p.gamma);
  j["normal"] = Vector(p.normal);
  j["array"] = array.name();
  j["face_gimbal"] = p.face_gimbal < 0 ? nlohmann::ordered_json(nullptr)
                                       : nlohmann::ordered_json(p.face_gimbal + 1);
  j["converged"] = p.converged;
  return j;
}
}  // namespace

Action AddEnvelope(CLI::App& app) {
  auto a = std::make_shared<EnvelopeArgs>();
  CLI::App* cmd =
      app.add_subcommand("envelope", "Radius of the momentum envelope along a direction (JSON)");
  AddList(cmd, "--direction", &a->direction, "x,y,z (nonzero, need not be unit)")->required();
  AddArrayOptions(cmd, &a->array);
  return JsonAction(cmd, [a] { return Envelope(*a); });
}

}  // namespace cmglab::cli
