#include "rangefit/surface_refinement.h"

#include <tbb/parallel_for.h>

#include <Eigen/IterativeLinearSolvers>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>

namespace headclone {

namespace {

// Index of (row, col) among a column-major sparse matrix's stored values, or -1.
int ValueIndex(const Eigen::SparseMatrix<double>& M, int row, int col) {
  const int* begin = M.innerIndexPtr() + M.outerIndexPtr()[col];
  const int* end = M.innerIndexPtr() + M.outerIndexPtr()[col + 1];
  const int* it = std::lower_bound(begin, end, row);
  return it != end && *it == row ? static_cast<int>(it - M.innerIndexPtr()) : -1;
}

// The refinement's preconditioner for Eigen's conjugate gradient (its Preconditioner interface:
// compute, solve, info): the inverses of the matrix's 3 x 3 diagonal blocks (one vertex's
// coordinates), read from its lower triangle.
class BlockJacobiPreconditioner {
 public:
  BlockJacobiPreconditioner() = default;
  template <typename MatrixType>
  explicit BlockJacobiPreconditioner(const MatrixType& A) {
    compute(A);
  }
  template <typename MatrixType>
  BlockJacobiPreconditioner& analyzePattern(const MatrixType&) {
    return *this;
  }
  template <typename MatrixType>
  BlockJacobiPreconditioner& factorize(const MatrixType& A) {
    const Eigen::Index blocks = A.cols() / 3;
    std::vector<Eigen::Matrix3d> B(blocks, Eigen::Matrix3d::Zero());
    for (Eigen::Index c = 0; c < A.outerSize(); ++c)
      for (typename MatrixType::InnerIterator it(A, c); it; ++it)
        if (it.row() / 3 == c / 3 && it.row() >= c)
          B[c / 3](it.row() % 3, c % 3) = B[c / 3](c % 3, it.row() % 3) = it.value();
    inverse_.resize(blocks);
    for (Eigen::Index i = 0; i < blocks; ++i) inverse_[i] = B[i].inverse();
    return *this;
  }
  template <typename MatrixType>
  BlockJacobiPreconditioner& compute(const MatrixType& A) {
    return factorize(A);
  }
  template <typename Rhs>
  Eigen::VectorXd solve(const Rhs& r) const {
    Eigen::VectorXd z(r.size());
    for (size_t i = 0; i < inverse_.size(); ++i)
      z.segment<3>(3 * i) = inverse_[i] * r.template segment<3>(3 * i);
    return z;
  }
  Eigen::ComputationInfo info() const { return Eigen::Success; }

 private:
  std::vector<Eigen::Matrix3d> inverse_;
};

// Conjugate gradients on the lower triangle `A` (symmetric positive definite), from the guess in
// *x until |b - A x| <= tolerance |b| or `max_iterations`. Returns the iterations Eigen counts
// (the last, converging one not included) and whether the tolerance was reached.
int SolveCg(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b, double tolerance,
            int max_iterations, Eigen::VectorXd* x, bool* converged) {
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower, BlockJacobiPreconditioner> cg;
  cg.setTolerance(tolerance);
  cg.setMaxIterations(max_iterations);
  cg.compute(A);
  *x = cg.solveWithGuess(b, *x);
  *converged = cg.info() == Eigen::Success;
  return static_cast<int>(cg.iterations());
}

// Which vertices move, which the scan pulls, which are held; the unknowns' numbering and the fit
// faces.
void ChooseUnknowns(const Mesh& m, const ScanTopology& topo, SurfaceRefinementSystem* sys) {
  const int nv = m.num_vertices();
  sys->movable.assign(nv, 0);
  sys->pulled.assign(nv, 0);
  sys->anchored.assign(nv, 0);
  sys->unknown.assign(nv, -1);
  int n = 0;
  for (int v = 0; v < nv; ++v) {
    sys->movable[v] = (topo.skin[v] || topo.hair[v]) && !topo.neighbours[v].empty();
    sys->pulled[v] = sys->movable[v] && topo.skin[v] && !topo.held[v] && !topo.no_data[v];
    sys->anchored[v] = sys->movable[v] && !sys->pulled[v] && (topo.held[v] || topo.hair[v]);
    sys->pulled_count += sys->pulled[v];
    if (sys->movable[v]) sys->unknown[v] = n++;
  }
  for (int f = 0; f < m.num_faces(); ++f)
    if (sys->pulled[m.F(f, 0)] && sys->pulled[m.F(f, 1)] && sys->pulled[m.F(f, 2)])
      sys->fit_faces.push_back(f);
  sys->Ffit.resize(sys->fit_faces.size(), 3);
  for (size_t i = 0; i < sys->fit_faces.size(); ++i) sys->Ffit.row(i) = m.F.row(sys->fit_faces[i]);
}

// Where each per-round entry goes among H0's stored values.
void LocateEntries(SurfaceRefinementSystem* sys) {
  const int n = static_cast<int>(sys->H0.rows()) / 3;
  sys->diag_at.assign(9 * static_cast<size_t>(n), -1);
  for (int i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b <= a; ++b)
        sys->diag_at[9 * i + 3 * a + b] = ValueIndex(sys->H0, 3 * i + a, 3 * i + b);
  sys->face_at.assign(81 * sys->fit_faces.size(), -1);
  for (size_t fi = 0; fi < sys->fit_faces.size(); ++fi)
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l) {
        const int ik = sys->unknown[sys->Ffit(fi, k)], il = sys->unknown[sys->Ffit(fi, l)];
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b)
            if (3 * ik + a >= 3 * il + b)
              sys->face_at[81 * fi + 27 * k + 9 * l + 3 * a + b] =
                  ValueIndex(sys->H0, 3 * ik + a, 3 * il + b);
      }
}

}  // namespace

SurfaceRefinementSystem PrepareSurfaceRefinement(const Mesh& m, const ScanTopology& topo,
                                                 const SurfaceRefinementOptions& options) {
  SurfaceRefinementSystem sys;
  ChooseUnknowns(m, topo, &sys);
  const int nv = m.num_vertices();
  int n = 0;
  for (int v = 0; v < nv; ++v) n += sys.movable[v];
  // Constant terms: smoothness * sum_v (x_v - mean of its neighbours)^2 per axis, and the holds of
  // hair, ears and the back of the head. Zeros complete the pattern of the per-round terms.
  std::vector<Eigen::Triplet<double>> t;
  auto add = [&](int vi, int vj, int a, int b, double w) {  // lower triangle only
    const int r = 3 * vi + a, c = 3 * vj + b;
    if (r >= c) t.emplace_back(r, c, w);
  };
  const double ws = options.smoothness, wh = options.hold_weight;
  for (int v = 0; v < nv; ++v) {
    if (!sys.movable[v]) continue;
    const auto& nb = topo.neighbours[v];
    std::vector<std::pair<int, double>> row{{v, 1.0}};
    for (int j : nb) row.emplace_back(j, -1.0 / nb.size());
    for (const auto& [i, ci] : row)
      for (const auto& [j, cj] : row)
        if (sys.unknown[i] >= 0 && sys.unknown[j] >= 0)
          for (int a = 0; a < 3; ++a) add(sys.unknown[i], sys.unknown[j], a, a, ws * ci * cj);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        add(sys.unknown[v], sys.unknown[v], a, b, sys.anchored[v] && a == b ? wh : 0);
  }
  for (int f : sys.fit_faces)
    for (int k = 0; k < 3; ++k)
      for (int l = 0; l < 3; ++l)
        for (int a = 0; a < 3; ++a)
          for (int b = 0; b < 3; ++b) add(sys.unknown[m.F(f, k)], sys.unknown[m.F(f, l)], a, b, 0);
  sys.H0.resize(3 * n, 3 * n);
  sys.H0.setFromTriplets(t.begin(), t.end());
  LocateEntries(&sys);
  return sys;
}

namespace {

// One scan's rounds: the constant right-hand side, then per round the closest-point terms on a
// copy of H0's values and the solve.
class Rounds {
 public:
  Rounds(const SurfaceRefinementSystem& sys, const ScanTopology& topo, const Eigen::MatrixXi& F,
         const SurfaceIndex& scan, bool oriented, const SurfaceRefinementOptions& options)
      : sys_(sys),
        topo_(topo),
        F_(F),
        scan_(scan),
        oriented_(oriented),
        o_(options),
        nv_(static_cast<int>(sys.unknown.size())),
        n_(static_cast<int>(sys.H0.rows()) / 3),
        H_(sys.H0),
        rhs_(3 * n_),
        pulling_(nv_, 0),
        hits_(nv_) {
    // Scan samples (at most max_samples, evenly strided), off the scan's boundary.
    const int stride = std::max<int>(1, static_cast<int>(scan.V().rows() / o_.max_samples));
    for (int q = 0; q < scan.V().rows(); q += stride)
      if (!scan.BoundaryVertex(q)) samples_.push_back(q);
  }

  // The right-hand side's constant part. The Laplacian keeps the coarse (DFFD) shape's: the
  // generic head's smooth local detail, not the fine fit's terraces. Vertices that do not move
  // (eyes, teeth) enter at their places in V.
  void SetConstantTerms(const Eigen::MatrixXd& coarse, const Eigen::MatrixXd& V) {
    const double ws = o_.smoothness, wh = o_.hold_weight;
    rhs0_ = Eigen::VectorXd::Zero(3 * n_);
    for (int v = 0; v < nv_; ++v) {
      if (!sys_.movable[v]) continue;
      const auto& nb = topo_.neighbours[v];
      Eigen::Vector3d mean = Eigen::Vector3d::Zero(), fixed = Eigen::Vector3d::Zero();
      for (int j : nb) {
        mean += coarse.row(j).transpose();
        if (sys_.unknown[j] < 0) fixed -= V.row(j).transpose() / nb.size();
      }
      const Eigen::Vector3d r = coarse.row(v).transpose() - mean / nb.size() - fixed;
      rhs0_.segment<3>(3 * sys_.unknown[v]) += ws * r;
      for (int j : nb)
        if (sys_.unknown[j] >= 0) rhs0_.segment<3>(3 * sys_.unknown[j]) -= ws / nb.size() * r;
      if (sys_.anchored[v]) rhs0_.segment<3>(3 * sys_.unknown[v]) += wh * coarse.row(v).transpose();
    }
  }

  // One round from the shape *cur: its normal equations, solved by conjugate gradients from
  // *cur, which takes the solution.
  void Round(Eigen::MatrixXd* cur, ScanFitSummary* sum) {
    std::copy(sys_.H0.valuePtr(), sys_.H0.valuePtr() + sys_.H0.nonZeros(), H_.valuePtr());
    rhs_ = rhs0_;
    PullVertices(*cur);
    PullScanPoints(*cur);
    Eigen::VectorXd x(3 * n_);
    for (int v = 0; v < nv_; ++v)
      if (sys_.unknown[v] >= 0) x.segment<3>(3 * sys_.unknown[v]) = cur->row(v).transpose();
    bool converged = false;
    sum->refine_iterations +=
        SolveCg(H_, rhs_, o_.solver_tolerance, o_.solver_max_iterations, &x, &converged);
    sum->refine_capped_rounds += !converged;
    for (int v = 0; v < nv_; ++v)
      if (sys_.unknown[v] >= 0) cur->row(v) = x.segment<3>(3 * sys_.unknown[v]).transpose();
  }

  // The vertices that pulled in the last round: their RMS distance to the scan from `cur`.
  void Measure(const Eigen::MatrixXd& cur, ScanFitSummary* sum) {
    tbb::parallel_for(0, nv_, [&](int v) {
      if (pulling_[v]) hits_[v] = scan_.Closest(cur.row(v).transpose());
    });
    double ss = 0;
    int count = 0;
    for (int v = 0; v < nv_; ++v)
      if (pulling_[v]) ss += hits_[v].distance * hits_[v].distance, ++count;
    sum->refined_vertices = count;
    sum->refine_rms_mm = count ? std::sqrt(ss / count) : 0;
  }

 private:
  // Surfaces pull only when they face the same way: with the scan's winding known, the inside of
  // the lips or the nostrils never pulls the outside of the head.
  bool Agree(const Eigen::Vector3d& a, const Eigen::Vector3d& b) const {
    return (oriented_ ? a.dot(b) : std::abs(a.dot(b))) > o_.normal_agreement_cosine;
  }

  // Head vertices toward their closest scan points: point-to-plane plus a point-to-point share,
  // (n n^T + wp I) (x - p).
  void PullVertices(const Eigen::MatrixXd& cur) {
    double* h = H_.valuePtr();
    const double wp = o_.point_weight;
    const Eigen::MatrixXd normals = ComputeVertexNormals(cur, F_);
    tbb::parallel_for(0, nv_, [&](int v) {  // the queries in parallel, the sums in order
      if (sys_.pulled[v]) hits_[v] = scan_.Closest(cur.row(v).transpose());
    });
    for (int v = 0; v < nv_; ++v) {
      if (!sys_.pulled[v]) continue;
      const SurfaceIndex::Hit& hit = hits_[v];
      pulling_[v] = hit.distance < o_.max_distance_mm && !hit.on_boundary &&
                    Agree(hit.normal, normals.row(v).transpose());
      if (!pulling_[v]) continue;
      const Eigen::Matrix3d M =
          hit.normal * hit.normal.transpose() + wp * Eigen::Matrix3d::Identity();
      const int i = sys_.unknown[v];
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b <= a; ++b) h[sys_.diag_at[9 * i + 3 * a + b]] += M(a, b);
      rhs_.segment<3>(3 * i) += M * hit.point;
    }
  }

  // Scan points toward their closest points on the head (the other direction: the head's
  // triangles, not only its vertices, come to lie on the scan), weighted so that both directions
  // count alike.
  void PullScanPoints(const Eigen::MatrixXd& cur) {
    SurfaceIndex head_surface;
    if (sys_.fit_faces.empty() || !SurfaceIndex::Build(cur, sys_.Ffit, &head_surface).ok()) return;
    struct Pull {
      Eigen::Vector3d point, normal, bary;
      int face;
    };
    std::vector<Pull> pulls;
    sample_hits_.resize(samples_.size());
    tbb::parallel_for(size_t{0}, samples_.size(), [&](size_t i) {
      sample_hits_[i] = head_surface.Closest(scan_.V().row(samples_[i]).transpose());
    });
    for (size_t i = 0; i < samples_.size(); ++i) {
      const int q = samples_[i];
      const Eigen::Vector3d p = scan_.V().row(q).transpose();
      const SurfaceIndex::Hit& hit = sample_hits_[i];
      if (hit.distance > o_.max_distance_mm || hit.on_boundary) continue;
      const Eigen::Vector3d nq = scan_.N().row(q).transpose();
      if (!Agree(nq, hit.normal)) continue;
      pulls.push_back({p, nq, hit.bary, hit.face});
    }
    double* h = H_.valuePtr();
    const double wp = o_.point_weight;
    const double w = pulls.empty() ? 0.0 : static_cast<double>(sys_.pulled_count) / pulls.size();
    for (const Pull& pl : pulls) {
      const Eigen::Matrix3d M =
          w * (pl.normal * pl.normal.transpose() + wp * Eigen::Matrix3d::Identity());
      const Eigen::Vector3d Mp = M * pl.point;
      const int* at = &sys_.face_at[81 * static_cast<size_t>(pl.face)];
      for (int k = 0; k < 3; ++k) {
        rhs_.segment<3>(3 * sys_.unknown[sys_.Ffit(pl.face, k)]) += pl.bary[k] * Mp;
        for (int l = 0; l < 3; ++l) {
          const double c = pl.bary[k] * pl.bary[l];
          for (int e = 0; e < 9; ++e)
            if (at[9 * (3 * k + l) + e] >= 0) h[at[9 * (3 * k + l) + e]] += c * M(e / 3, e % 3);
        }
      }
    }
  }

  const SurfaceRefinementSystem& sys_;
  const ScanTopology& topo_;
  const Eigen::MatrixXi& F_;
  const SurfaceIndex& scan_;
  const bool oriented_;
  const SurfaceRefinementOptions& o_;
  const int nv_, n_;
  Eigen::SparseMatrix<double> H_;
  Eigen::VectorXd rhs0_, rhs_;
  std::vector<int> samples_;
  std::vector<char> pulling_;
  std::vector<SurfaceIndex::Hit> hits_, sample_hits_;
};

}  // namespace

void RefineSurface(const SurfaceRefinementSystem& system, const ScanTopology& topology,
                   const Eigen::MatrixXi& F, const SurfaceIndex& scan, bool oriented,
                   const Eigen::MatrixXd& coarse, const SurfaceRefinementOptions& options,
                   Eigen::MatrixXd* V, ScanFitSummary* summary) {
  Rounds rounds(system, topology, F, scan, oriented, options);
  rounds.SetConstantTerms(coarse, *V);
  Eigen::MatrixXd cur = *V;
  for (int round = 0; round < options.rounds; ++round) rounds.Round(&cur, summary);
  rounds.Measure(cur, summary);
  *V = cur;
}

}  // namespace headclone
