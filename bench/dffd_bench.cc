// dffd_bench: Dirichlet FFD cost on the generic head (164 feature points + 27 box points, every
// vertex), as JSON on stdout: Sibson precompute once per control set, then apply per fit/frame.
//
// Usage: dffd_bench [--repeat N]

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "bench_args.h"
#include "core/generic_head.h"
#include "deform/dirichlet_ffd.h"

int main(int argc, char** argv) {
  using namespace headclone;
  int repeat = 5;
  int exit_code = 0;
  if (!bench::ParseBenchArgs(argc, argv, "Usage: dffd_bench [--repeat N]",
                             {bench::IntOption("--repeat", &repeat, 1)}, &exit_code))
    return exit_code;
  GenericHead head;
  Status s = LoadGenericHead(DefaultGenericModelsFolder(), &head);
  if (!s.ok()) {
    std::fprintf(stderr, "%s\n", s.message().c_str());
    return 3;
  }
  const Eigen::MatrixXd& V = head.mesh.V;
  Eigen::MatrixXd C(head.points.size(), 3);
  std::vector<int> bound(V.rows(), -1);
  for (size_t i = 0; i < head.points.size(); ++i) {
    C.row(i) = V.row(head.points[i].vertex);
    bound[head.points[i].vertex] = static_cast<int>(i);
  }
  auto median = [](std::vector<double> t) {
    std::sort(t.begin(), t.end());
    return t[t.size() / 2];
  };
  std::vector<double> pre, apply;
  DirichletFfdSummary summary;
  DirichletFfd ffd;
  for (int r = 0; r < repeat; ++r) {
    const auto a = std::chrono::steady_clock::now();
    s = DirichletFfd::Precompute(C, V, bound, DirichletFfdOptions(), &ffd, &summary);
    pre.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
    if (!s.ok()) {
      std::fprintf(stderr, "%s\n", s.message().c_str());
      return 4;
    }
  }
  const Eigen::MatrixXd D = Eigen::MatrixXd::Constant(C.rows(), 3, 1.5);
  Eigen::MatrixXd out;
  for (int r = 0; r < 50 * repeat; ++r) {
    const auto a = std::chrono::steady_clock::now();
    out = ffd.Apply(D);
    apply.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - a).count());
  }
  nlohmann::json j{{"vertices", V.rows()},
                   {"controls", summary.controls},
                   {"box_points", summary.box_points},
                   {"mean_natural_neighbours", summary.mean_neighbours},
                   {"precompute_ms", median(pre)},
                   {"apply_us", median(apply)},
                   {"weights_nonzeros", ffd.weights().nonZeros()},
                   {"repeat", repeat}};
  std::printf("%s\n", j.dump(2).c_str());
  return 0;
}
