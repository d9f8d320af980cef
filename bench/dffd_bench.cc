// dffd_bench: Dirichlet FFD cost on the generic head (164 feature points + 27 box points, every
// vertex), as JSON on stdout: Sibson precompute once per control set, then apply per fit/frame.
//
// Usage: dffd_bench [--repeat N]

#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_common.h"
#include "core/generic_head.h"
#include "deform/dirichlet_ffd.h"

namespace headclone {
namespace {

int Run(int repeat) {
  GenericHead head;
  Status s = LoadGenericHead(DefaultGenericModelsFolder(), &head);
  if (!s.ok()) return bench::Fail(s, 3);
  const Eigen::MatrixXd& V = head.mesh.V;
  Eigen::MatrixXd C(head.points.size(), 3);
  std::vector<int> bound(V.rows(), -1);
  for (size_t i = 0; i < head.points.size(); ++i) {
    C.row(i) = V.row(head.points[i].vertex);
    bound[head.points[i].vertex] = static_cast<int>(i);
  }
  std::vector<double> pre;
  DirichletFfdSummary summary;
  DirichletFfd ffd;
  s = bench::TimeRuns(
      repeat,
      [&] { return DirichletFfd::Precompute(C, V, bound, DirichletFfdOptions(), &ffd, &summary); },
      &pre);
  if (!s.ok()) return bench::Fail(s, 4);
  const Eigen::MatrixXd D = Eigen::MatrixXd::Constant(C.rows(), 3, 1.5);
  Eigen::MatrixXd out;
  const std::vector<double> apply = bench::TimeRuns(50 * repeat, [&] { out = ffd.Apply(D); });
  return bench::PrintJson({{"vertices", V.rows()},
                           {"controls", summary.controls},
                           {"box_points", summary.box_points},
                           {"mean_natural_neighbours", summary.mean_neighbours},
                           {"precompute_ms", 1e3 * bench::Median(pre)},
                           {"apply_us", 1e6 * bench::Median(apply)},
                           {"weights_nonzeros", ffd.weights().nonZeros()},
                           {"repeat", repeat}});
}

}  // namespace
}  // namespace headclone

int main(int argc, char** argv) {
  using namespace headclone;
  int repeat = 5;
  return bench::RunBench(argc, argv, "Usage: dffd_bench [--repeat N]",
                         {bench::IntOption("--repeat", &repeat, 1)}, [&] { return Run(repeat); });
}
