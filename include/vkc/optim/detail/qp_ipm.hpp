/// @file
/// @brief Internals of the QP solver: the Mehrotra interior point (QpMethod::InteriorPoint) on a reduced KKT system
/// (single-variable bound rows folded into the diagonal of the x block), factorized by QpLdl in its own
/// fill-reducing order.
///
/// Uses the public types of vkc/optim/qp_types.hpp. Included by detail/qp_solver_core.hpp; include vkc/optim/qp.hpp,
/// not this header.
#pragma once

#include "vkc/optim/detail/qp_admm.hpp"
#include "vkc/optim/detail/qp_core.hpp"
#include "vkc/optim/detail/qp_impl.hpp"
#include "vkc/optim/qp_types.hpp"
#include "vkc/optim/detail/qp_ldl.hpp"

#include <Eigen/Core>
#include <Eigen/OrderingMethods>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cmath>
#include <limits>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

// GCC 12 reports false -Wmaybe-uninitialized warnings inside Eigen's AVX-512 packet reductions (-march=native).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace vkc::detail {

/// Largest number of nonzeros of an inequality row that the interior point folds into the x block of its reduced
/// Newton system as W_i a_i a_i' (instead of a row and column of its own). The trajectory's velocity and
/// acceleration limits have 2 and 3; their pairs lie on P's pattern (the smoothness cost), so folding them adds no
/// fill and removes about 40 % of the system's size. Longer rows (collision, closed chain) stay general.
inline constexpr int kIpmFoldMaxNonzeros = 3;

/// Largest share of new nodes (not in QpOrderingMemory's last order) with which the interior point still derives
/// its elimination order from the last one instead of a fresh AMD (an SCO's subproblems differ in their contact
/// rows, a few percent of the nodes; a different problem shares none).
inline constexpr double kIpmOrderReuseNewFraction = 0.25;
/// Largest nonzeros of L per node of a derived order, relative to the last AMD order's, that is kept (above it,
/// AMD orders the pattern afresh).
inline constexpr double kIpmOrderReuseFill = 1.15;

/// The Mehrotra interior point on the state of QpCore. It derives from QpAdmm (not from QpCore beside it): its
/// fallback is ADMM, and a single chain of bases keeps every member at a fixed offset in the hot loops.
class QpIpm : public QpAdmm {
 protected:
  // Reduced Newton system of the interior point. Rows that are not equalities and have at most one nonzero (bounds
  // on one variable: the SCO's trust box and slack >= 0 rows) are eliminated: their W_i a_ij^2 goes onto the
  // diagonal of P + sigma I and their right-hand side into the x rows, so the system is
  // [[P + sigma I + A_b' W_b A_b, A_g'], [A_g, -W_g^-1]] over the general rows g only. It is stored permuted in a
  // fill-reducing (AMD) order, so that each factorization works on it in place (no permuted copy); the ordering
  // and the symbolic analysis are redone only when the pattern changes. Fills the values of P and A_g.
  void ipmPrepare(const std::vector<char>& eq) {
    ipmSplitFoldedRows(eq);
    if (!ipmPatternUnchanged()) ipmAnalyzePattern();
    ipmFillValues();
  }

  // Which rows are folded into the x block and which are general (ipm_gen_, ipm_gpos_). A folded row with one
  // nonzero keeps its column and entry in ipm_fold_col_, ipm_fold_a_; one with 2 .. kIpmFoldMaxNonzeros (the
  // trajectory's velocity and acceleration limits) is listed in ipm_mf_rows_ with its entries by row (ipm_mf_ptr_,
  // ipm_mf_col_, ipm_mf_src_: the column and the entry's index in A's storage).
  void ipmSplitFoldedRows(const std::vector<char>& eq) {
    const int n = static_cast<int>(n_), m = static_cast<int>(m_);
    const int* Ao = A_.outerIndexPtr();
    const int* Ai = A_.innerIndexPtr();
    const double* Av = A_.valuePtr();
    std::vector<int> cnt(static_cast<std::size_t>(m), 0);
    ipm_fold_col_.assign(static_cast<std::size_t>(m), -1);
    ipm_fold_a_.setZero(m);
    for (int j = 0; j < n; ++j)
      for (int k = Ao[j]; k < Ao[j + 1]; ++k) {
        const std::size_t i = static_cast<std::size_t>(Ai[k]);
        ++cnt[i];
        ipm_fold_col_[i] = j;
        ipm_fold_a_[Ai[k]] = Av[k];
      }
    ipm_gen_.clear();
    ipm_gpos_.assign(static_cast<std::size_t>(m), -1);
    ipm_mf_rows_.clear();
    ipm_mf_ptr_.assign(1, 0);
    std::vector<int> mf_pos(static_cast<std::size_t>(m), -1);  // row -> index in ipm_mf_rows_
    for (int i = 0; i < m; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      if (eq[k] || cnt[k] > kIpmFoldMaxNonzeros) {
        ipm_gpos_[k] = static_cast<int>(ipm_gen_.size());
        ipm_gen_.push_back(i);
        ipm_fold_col_[k] = -1;
        ipm_fold_a_[i] = 0.0;
      } else if (cnt[k] == 0) {
        ipm_fold_col_[k] = -1;
      } else if (cnt[k] > 1) {
        mf_pos[k] = static_cast<int>(ipm_mf_rows_.size());
        ipm_mf_rows_.push_back(i);
        ipm_mf_ptr_.push_back(ipm_mf_ptr_.back() + cnt[k]);
        ipm_fold_col_[k] = -1;
        ipm_fold_a_[i] = 0.0;
      }
    }
    ipm_mf_col_.resize(static_cast<std::size_t>(ipm_mf_ptr_.back()));
    ipm_mf_src_.resize(static_cast<std::size_t>(ipm_mf_ptr_.back()));
    std::vector<int> fill(ipm_mf_ptr_.begin(), ipm_mf_ptr_.end() - 1);
    for (int j = 0; j < n; ++j)  // by column, so each row's entries are in increasing column order
      for (int k = Ao[j]; k < Ao[j + 1]; ++k) {
        const int r = mf_pos[static_cast<std::size_t>(Ai[k])];
        if (r < 0) continue;
        const std::size_t at = static_cast<std::size_t>(fill[static_cast<std::size_t>(r)]++);
        ipm_mf_col_[at] = j;
        ipm_mf_src_[at] = k;
      }
    ipmFindEliminatedColumns(mf_pos);
  }

  // Columns eliminated in closed form from the reduced system (ipm_el_col_): a column j whose P column holds only
  // its diagonal and whose A column has exactly one entry in a general row g, the others in folded single-variable
  // rows (no multi-nonzero folded row). Its x-block row is then h_j x_j + a_gj y_g = r_j with h_j its diagonal, so
  // x_j = (r_j - a_gj y_g) / h_j and the row node g gets -a_gj^2 / h_j on its diagonal and -a_gj r_j / h_j on its
  // right-hand side (a 1 x 1 Schur complement). The SCO's penalty slacks are such columns (one per hinge row, two
  // per equality row: about 40 % of the door act's reduced system), and AMD would order each of them first anyway
  // (degree 1), so the factorization is the same but for rounding, on a smaller system that orders, analyzes,
  // factorizes and solves faster.
  void ipmFindEliminatedColumns(const std::vector<int>& mf_pos) {
    const int n = static_cast<int>(n_);
    std::vector<char> off(static_cast<std::size_t>(n), 0);
    for (int j = 0; j < n; ++j)
      for (int k = Pu_.outerIndexPtr()[j]; k < Pu_.outerIndexPtr()[j + 1]; ++k) {
        const int i = Pu_.innerIndexPtr()[k];
        if (i != j) off[static_cast<std::size_t>(i)] = off[static_cast<std::size_t>(j)] = 1;
      }
    const int* Ao = A_.outerIndexPtr();
    const int* Ai = A_.innerIndexPtr();
    ipm_el_col_.clear();
    ipm_el_gen_.clear();
    ipm_el_src_.clear();
    for (int j = 0; j < n; ++j) {
      if (off[static_cast<std::size_t>(j)]) continue;
      int gen = 0, src = -1;
      bool ok = true;
      for (int k = Ao[j]; k < Ao[j + 1] && ok; ++k) {
        const std::size_t i = static_cast<std::size_t>(Ai[k]);
        if (ipm_gpos_[i] >= 0) ++gen, src = k;
        else if (mf_pos[i] >= 0) ok = false;
      }
      if (!ok || gen != 1) continue;
      ipm_el_col_.push_back(j);
      ipm_el_gen_.push_back(ipm_gpos_[static_cast<std::size_t>(Ai[src])]);
      ipm_el_src_.push_back(src);
    }
  }

  // The reduced pattern is a function of the patterns of P and A and of the general rows: true when those are the
  // ones last analyzed.
  bool ipmPatternUnchanged() const {
    const Eigen::Index n = n_;
    auto sameIdx = [](const std::vector<int>& v, const int* p, Eigen::Index size) {
      return static_cast<Eigen::Index>(v.size()) == size && std::equal(v.begin(), v.end(), p);
    };
    return ipm_analyzed_ && ipm_gen_ == ipm_key_gen_ && sameIdx(ipm_key_p_outer_, Pu_.outerIndexPtr(), n + 1) &&
           sameIdx(ipm_key_p_inner_, Pu_.innerIndexPtr(), Pu_.nonZeros()) &&
           sameIdx(ipm_key_a_outer_, A_.outerIndexPtr(), n + 1) &&
           sameIdx(ipm_key_a_inner_, A_.innerIndexPtr(), A_.nonZeros());
  }

  // New pattern: build the reduced upper triangle, order it (AMD), store it permuted with the slot of every source
  // entry (diagonal, P, A), and redo the symbolic analysis.
  void ipmAnalyzePattern() {
    const int n = static_cast<int>(n_);
    const int* Ao = A_.outerIndexPtr();
    const int* Ai = A_.innerIndexPtr();
    const int mg = static_cast<int>(ipm_gen_.size()), N = n + mg;
    const int nnz_p = static_cast<int>(Pu_.nonZeros());
    // full reduced index (x block, then general rows) -> index among the nodes kept (-1: eliminated column)
    std::vector<int> keep(static_cast<std::size_t>(N), 0);
    for (const int j : ipm_el_col_) keep[static_cast<std::size_t>(j)] = -1;
    int Nr = 0;
    for (int k = 0; k < N; ++k)
      if (keep[static_cast<std::size_t>(k)] == 0) keep[static_cast<std::size_t>(k)] = Nr++;
    // Unpermuted upper triangle; the values are codes naming the source of each entry: j < N the diagonal entry j,
    // N + k the k-th stored entry of P, N + nnz(P) + k the k-th stored entry of A.
    // Codes are offset by one: an entry that only a folded row's pair (j, k) creates sums to 0 (the pairs' own
    // triplets carry 0), and its slot is looked up after the permutation.
    std::vector<QpTriplet> trip;
    trip.reserve(static_cast<std::size_t>(N + nnz_p + A_.nonZeros()));
    auto kept = [&keep](int k) { return keep[static_cast<std::size_t>(k)]; };
    for (int j = 0; j < N; ++j)
      if (kept(j) >= 0) trip.emplace_back(kept(j), kept(j), static_cast<double>(j + 1));
    for (int j = 0; j < n; ++j)  // (an eliminated column has no off-diagonal entry of P)
      for (int k = Pu_.outerIndexPtr()[j]; k < Pu_.outerIndexPtr()[j + 1]; ++k)
        if (Pu_.innerIndexPtr()[k] < j)
          trip.emplace_back(kept(Pu_.innerIndexPtr()[k]), kept(j), static_cast<double>(N + k + 1));
    for (int j = 0; j < n; ++j) {
      if (kept(j) < 0) continue;  // its general row's entry goes through the Schur complement
      for (int k = Ao[j]; k < Ao[j + 1]; ++k) {
        const int g = ipm_gpos_[static_cast<std::size_t>(Ai[k])];
        if (g >= 0) trip.emplace_back(kept(j), kept(n + g), static_cast<double>(N + nnz_p + k + 1));
      }
    }
    for (std::size_t r = 0; r < ipm_mf_rows_.size(); ++r)
      for (int a = ipm_mf_ptr_[r]; a < ipm_mf_ptr_[r + 1]; ++a)
        for (int b = a + 1; b < ipm_mf_ptr_[r + 1]; ++b)
          trip.emplace_back(kept(ipm_mf_col_[static_cast<std::size_t>(a)]), kept(ipm_mf_col_[static_cast<std::size_t>(b)]),
                            0.0);
    SpMat Kr(Nr, Nr);
    Kr.setFromTriplets(trip.begin(), trip.end());
    Kr.makeCompressed();
    // the fill-reducing order: derived from the last one (QpOrderingMemory) when this pattern shares most of its
    // nodes and the factor stays about as sparse as AMD's was, else AMD
    QpOrderingMemory& mem = ipmOrderingMemory();
    const std::vector<std::uint64_t> hash = ipmNodeHashes(Kr, keep, n);
    std::vector<int> order;  // kept index -> position in the elimination order
    bool reused = false;
    if (mem.skip > 0) {
      --mem.skip;
    } else if (ipmReuseOrdering(Kr, hash, mem, order)) {
      ipmPermutedSystem(Kr, order, keep, nnz_p);
      reused = ipm_ldl_.Lp[static_cast<std::size_t>(Nr)] <= kIpmOrderReuseFill * mem.amd_fill_per_node * Nr;
      // a derived order that was too dense costs an analysis: after each such failure in a row, skip twice as
      // many patterns before trying again (up to 16), so that a problem whose contacts move the fill (a chain
      // without closed-chain rows) pays little for trying
      mem.backoff = reused ? 0 : std::min(2 * mem.backoff + 1, 16);
      mem.skip = mem.backoff;
    }
    if (reused) {
      ++mem.reused_orderings;
    } else {
      ipmAmdOrder(Kr, order);
      ipmPermutedSystem(Kr, order, keep, nnz_p);
      mem.amd_fill_per_node = Nr > 0 ? static_cast<double>(ipm_ldl_.Lp[static_cast<std::size_t>(Nr)]) / Nr : 0.0;
      ++mem.amd_orderings;
    }
    mem.order.assign(static_cast<std::size_t>(Nr), 0);
    for (int c = 0; c < Nr; ++c) mem.order[static_cast<std::size_t>(order[static_cast<std::size_t>(c)])] = hash[static_cast<std::size_t>(c)];
    ipm_key_gen_ = ipm_gen_;
    ipm_key_p_outer_.assign(Pu_.outerIndexPtr(), Pu_.outerIndexPtr() + n + 1);
    ipm_key_p_inner_.assign(Pu_.innerIndexPtr(), Pu_.innerIndexPtr() + nnz_p);
    ipm_key_a_outer_.assign(Ao, Ao + n + 1);
    ipm_key_a_inner_.assign(Ai, Ai + A_.nonZeros());
    ipm_analyzed_ = true;
    ++symbolic_count_;
  }

  // The solver's ordering memory: QpSettings::ordering_memory when given, else its own.
  QpOrderingMemory& ipmOrderingMemory() { return settings_.ordering_memory ? *settings_.ordering_memory : ipm_memory_; }

  // A hash per node of the kept reduced system Kr (upper triangle): a variable by its index, a general row by the
  // indices of its variables (the entries of its column of Kr above the diagonal: rows follow the variables).
  static std::vector<std::uint64_t> ipmNodeHashes(const SpMat& Kr, const std::vector<int>& keep, int n) {
    const int Nr = static_cast<int>(Kr.cols());
    std::vector<int> full(static_cast<std::size_t>(Nr), 0);
    for (std::size_t k = 0; k < keep.size(); ++k)
      if (keep[k] >= 0) full[static_cast<std::size_t>(keep[k])] = static_cast<int>(k);
    auto mix = [](std::uint64_t h, std::uint64_t v) { return (h ^ v) * 1099511628211ull; };  // FNV-1a steps
    std::vector<std::uint64_t> hash(static_cast<std::size_t>(Nr));
    for (int c = 0; c < Nr; ++c) {
      const int k = full[static_cast<std::size_t>(c)];
      std::uint64_t h = mix(14695981039346656037ull, k < n ? 1u : 2u);
      if (k < n) {
        h = mix(h, static_cast<std::uint64_t>(k));
      } else {
        for (SpMat::InnerIterator it(Kr, c); it; ++it)
          if (it.row() != c) h = mix(h, static_cast<std::uint64_t>(full[static_cast<std::size_t>(it.row())]));
      }
      hash[static_cast<std::size_t>(c)] = h;
    }
    return hash;
  }

  // An elimination order for Kr from the memory's last one: a node whose hash it holds takes that node's place
  // (repeated hashes in turn), a new node goes just before its earliest such neighbour (first when it has none).
  // False when the memory is empty or more than kIpmOrderReuseNewFraction of the nodes are new.
  static bool ipmReuseOrdering(const SpMat& Kr, const std::vector<std::uint64_t>& hash, const QpOrderingMemory& mem,
                               std::vector<int>& order) {
    const int Nr = static_cast<int>(Kr.cols());
    if (mem.order.empty() || !(mem.amd_fill_per_node > 0.0)) return false;
    std::unordered_map<std::uint64_t, std::pair<std::vector<int>, std::size_t>> at;  // hash -> old places, next
    at.reserve(mem.order.size());
    for (std::size_t p = 0; p < mem.order.size(); ++p) at[mem.order[p]].first.push_back(static_cast<int>(p));
    const double none = std::numeric_limits<double>::infinity();
    std::vector<double> place(static_cast<std::size_t>(Nr), none);
    std::vector<char> matched(static_cast<std::size_t>(Nr), 0);
    int fresh = 0;
    for (int c = 0; c < Nr; ++c) {
      auto it = at.find(hash[static_cast<std::size_t>(c)]);
      if (it != at.end() && it->second.second < it->second.first.size()) {
        place[static_cast<std::size_t>(c)] = it->second.first[it->second.second++];
        matched[static_cast<std::size_t>(c)] = 1;
      } else {
        ++fresh;
      }
    }
    if (fresh > kIpmOrderReuseNewFraction * Nr) return false;
    std::vector<double> before(static_cast<std::size_t>(Nr), none);  // earliest matched neighbour of a new node
    for (int c = 0; c < Nr; ++c)
      for (SpMat::InnerIterator it(Kr, c); it; ++it) {
        const std::size_t r = static_cast<std::size_t>(it.row()), cc = static_cast<std::size_t>(c);
        if (r == cc) continue;
        if (!matched[r] && matched[cc]) before[r] = std::min(before[r], place[cc]);
        if (!matched[cc] && matched[r]) before[cc] = std::min(before[cc], place[r]);
      }
    for (std::size_t c = 0; c < place.size(); ++c)
      if (!matched[c]) place[c] = std::isfinite(before[c]) ? before[c] - 0.5 : -1.0;
    std::vector<int> idx(static_cast<std::size_t>(Nr));
    for (int c = 0; c < Nr; ++c) idx[static_cast<std::size_t>(c)] = c;
    std::sort(idx.begin(), idx.end(), [&place](int a, int b) {
      const double pa = place[static_cast<std::size_t>(a)], pb = place[static_cast<std::size_t>(b)];
      return pa < pb || (pa == pb && a < b);
    });
    order.assign(static_cast<std::size_t>(Nr), 0);
    for (int k = 0; k < Nr; ++k) order[static_cast<std::size_t>(idx[static_cast<std::size_t>(k)])] = k;
    return true;
  }

  // AMD's elimination order of Kr (kept index -> position).
  static void ipmAmdOrder(const SpMat& Kr, std::vector<int>& order) {
    const int Nr = static_cast<int>(Kr.cols());
    Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> pinv;
    // The self-adjoint overload orders the full symmetric pattern directly (the same ordering as
    // SimplicialLDLT's, without its A + A' pattern pass).
    Eigen::AMDOrdering<int> amd;
    amd(Kr.selfadjointView<Eigen::Upper>(), pinv);
    order.assign(static_cast<std::size_t>(Nr), 0);
    for (int k = 0; k < Nr; ++k) order[static_cast<std::size_t>(pinv.size() == Nr ? pinv.indices()[k] : k)] = k;
  }

  // The reduced system stored permuted in `order` (ipm_Kp_), the slot of every source entry (diagonal, P, A, the
  // folded rows' pairs), the eliminated columns' row positions, and the symbolic analysis of the factor.
  void ipmPermutedSystem(const SpMat& Kr, const std::vector<int>& order, const std::vector<int>& keep, int nnz_p) {
    const int n = static_cast<int>(n_), N = static_cast<int>(keep.size()), Nr = static_cast<int>(Kr.cols());
    auto kept = [&keep](int k) { return keep[static_cast<std::size_t>(k)]; };
    ipm_perm_.resize(static_cast<std::size_t>(N));
    for (int k = 0; k < N; ++k)
      ipm_perm_[static_cast<std::size_t>(k)] = kept(k) < 0 ? -1 : order[static_cast<std::size_t>(kept(k))];
    std::vector<QpTriplet> tp;
    tp.reserve(static_cast<std::size_t>(Kr.nonZeros()));
    for (int j = 0; j < Nr; ++j)
      for (SpMat::InnerIterator it(Kr, j); it; ++it) {
        const int a = order[static_cast<std::size_t>(it.row())], b = order[static_cast<std::size_t>(j)];
        tp.emplace_back(std::min(a, b), std::max(a, b), it.value());
      }
    ipm_Kp_.resize(Nr, Nr);
    ipm_Kp_.setFromTriplets(tp.begin(), tp.end());
    ipm_Kp_.makeCompressed();
    ipm_diag_slot_.assign(static_cast<std::size_t>(N), -1);
    ipm_p_slot_.assign(static_cast<std::size_t>(nnz_p), -1);
    ipm_a_slot_.assign(static_cast<std::size_t>(A_.nonZeros()), -1);
    for (int sl = 0; sl < static_cast<int>(ipm_Kp_.nonZeros()); ++sl) {
      const int code = static_cast<int>(ipm_Kp_.valuePtr()[sl]) - 1;
      if (code < 0) continue;  // created by folded rows only
      if (code < N) ipm_diag_slot_[static_cast<std::size_t>(code)] = sl;
      else if (code < N + nnz_p) ipm_p_slot_[static_cast<std::size_t>(code - N)] = sl;
      else ipm_a_slot_[static_cast<std::size_t>(code - N - nnz_p)] = sl;
    }
    // the slot of every pair of every multi-nonzero folded row, in the order ipmFactorizeNewtonSystem() visits them
    ipm_mf_pair_slot_.clear();
    for (std::size_t r = 0; r < ipm_mf_rows_.size(); ++r)
      for (int a = ipm_mf_ptr_[r]; a < ipm_mf_ptr_[r + 1]; ++a)
        for (int b = a + 1; b < ipm_mf_ptr_[r + 1]; ++b) {
          const int pa = ipm_perm_[static_cast<std::size_t>(ipm_mf_col_[static_cast<std::size_t>(a)])];
          const int pb = ipm_perm_[static_cast<std::size_t>(ipm_mf_col_[static_cast<std::size_t>(b)])];
          const int row = std::min(pa, pb), col = std::max(pa, pb);
          const int* begin = ipm_Kp_.innerIndexPtr() + ipm_Kp_.outerIndexPtr()[col];
          const int* end = ipm_Kp_.innerIndexPtr() + ipm_Kp_.outerIndexPtr()[col + 1];
          ipm_mf_pair_slot_.push_back(static_cast<int>(std::lower_bound(begin, end, row) - ipm_Kp_.innerIndexPtr()));
        }
    ipm_el_rowpos_.resize(ipm_el_col_.size());
    for (std::size_t e = 0; e < ipm_el_col_.size(); ++e)
      ipm_el_rowpos_[e] = ipm_perm_[static_cast<std::size_t>(n + ipm_el_gen_[e])];
    ipm_ldl_.analyze(ipm_Kp_);
  }

  // Values of P (its diagonal plus sigma into ipm_hdiag_) and of the general rows of A into the permuted system.
  void ipmFillValues() {
    const int n = static_cast<int>(n_);
    const double* Av = A_.valuePtr();
    double* kv = ipm_Kp_.valuePtr();
    for (const int sl : ipm_mf_pair_slot_) kv[sl] = 0.0;
    ipm_hdiag_.setConstant(n, settings_.sigma);
    for (int j = 0; j < n; ++j)
      for (int k = Pu_.outerIndexPtr()[j]; k < Pu_.outerIndexPtr()[j + 1]; ++k) {
        if (Pu_.innerIndexPtr()[k] == j) ipm_hdiag_[j] += Pu_.valuePtr()[k];
        else if (Pu_.innerIndexPtr()[k] < j) kv[ipm_p_slot_[static_cast<std::size_t>(k)]] = Pu_.valuePtr()[k];
      }
    for (int k = 0; k < static_cast<int>(A_.nonZeros()); ++k) {
      const int sl = ipm_a_slot_[static_cast<std::size_t>(k)];
      if (sl >= 0) kv[sl] = Av[k];
    }
    ipm_mf_pair_base_.resize(ipm_mf_pair_slot_.size());
    for (std::size_t p = 0; p < ipm_mf_pair_slot_.size(); ++p) ipm_mf_pair_base_[p] = kv[ipm_mf_pair_slot_[p]];
    ipm_rp_.resize(ipm_Kp_.cols());
    ipm_el_a_.resize(static_cast<Eigen::Index>(ipm_el_col_.size()));
    for (std::size_t e = 0; e < ipm_el_col_.size(); ++e) ipm_el_a_[static_cast<Eigen::Index>(e)] = Av[ipm_el_src_[e]];
    ipm_el_ah_.resize(ipm_el_a_.size());
    ipm_el_hinv_.resize(ipm_el_a_.size());
  }

  // Solve the factorized reduced system for rhs (unpermuted order, eliminated columns included), in place: the
  // eliminated columns' right-hand sides condensed onto their rows, the factorized system solved, then their
  // values recovered, x_j = (r_j - a_gj y_g) / h_j.
  void ipmSolveReduced(Eigen::VectorXd& v) {
    const Eigen::Index N = v.size();
    for (Eigen::Index k = 0; k < N; ++k) {
      const int p = ipm_perm_[static_cast<std::size_t>(k)];
      if (p >= 0) ipm_rp_[p] = v[k];
    }
    const std::size_t ne = ipm_el_col_.size();
    for (std::size_t e = 0; e < ne; ++e)
      ipm_rp_[ipm_el_rowpos_[e]] -= ipm_el_ah_[static_cast<Eigen::Index>(e)] * v[ipm_el_col_[e]];
    ipm_ldl_.solveInPlace(ipm_rp_);
    for (Eigen::Index k = 0; k < N; ++k) {
      const int p = ipm_perm_[static_cast<std::size_t>(k)];
      if (p >= 0) v[k] = ipm_rp_[p];
    }
    for (std::size_t e = 0; e < ne; ++e) {
      const Eigen::Index j = ipm_el_col_[e];
      v[j] = (v[j] - ipm_el_a_[static_cast<Eigen::Index>(e)] * ipm_rp_[ipm_el_rowpos_[e]]) *
             ipm_el_hinv_[static_cast<Eigen::Index>(e)];
    }
  }

  // Working arrays of one interior-point solve (scaled space). Rows with a finite lower bound get a slack
  // s_l = a_i'x - l_i >= 0 and a multiplier lam_l >= 0, rows with a finite upper bound s_u = u_i - a_i'x and lam_u;
  // equality rows a multiplier y_e. A side without a finite bound has mask 0, slack 1 and multiplier 0, so that
  // every update is branch-free and leaves it inert.
  struct IpmIterate {
    static constexpr double kEqReg = 1e-8;   // regularization of the equality rows' diagonal
    static constexpr double kWMin = 1e-13;   // clamp of the barrier weights W_i
    static constexpr double kWMax = 1e13;
    static constexpr double kFrac = 0.995;   // fraction of the step to the boundary taken
    static constexpr int kRefine = 1;        // iterative-refinement passes of a Newton solve
    // Floor of the initial slacks: an interior point gains little from the previous solution (it lies on the
    // boundary), so every solve starts cold from x = 0 with unit multipliers and slacks at least this.
    static constexpr double kSlack0 = 0.1;

    std::vector<char> eq;                 // row i is an equality
    Eigen::ArrayXd fu, fl, fe, uf, lf, b;  // masks of the upper / lower / equality sides, finite bounds, equality rhs
    double ncomp = 0.0;                   // number of complementarity pairs
    double dgap = 0.0;                    // unscaled duality gap |x'Px + q'x + support| (ipmResiduals())
    Eigen::Index N = 0;                   // size of the reduced Newton system
    std::size_t mg = 0;                   // number of general (unfolded) rows
    std::vector<int> fold_rows;           // folded rows with one nonzero
    Eigen::VectorXd x, Ax;
    Eigen::ArrayXd sl, ll, su, lu, ye, W;
    Eigen::VectorXd y, Px, Aty, rd, rhs, sol, t, hd, dx, dy, corr;
    Eigen::ArrayXd ru, rl, rlc, ruc, ci, dsl, dsu, dll, dlu, dye;
    Eigen::ArrayXd dsl_a, dsu_a, dll_a, dlu_a;
    Eigen::ArrayXd Einv;
    Eigen::VectorXd Dinv;
    double cinv = 1.0, q_norm = 0.0, w_max = 0.0, gap = 0.0;
    // best iterate so far (near the solution the Newton systems get ill-conditioned and a step can undo progress)
    Residuals best_r;
    double best_score = std::numeric_limits<double>::infinity();
    int best_it = 0;
    Eigen::VectorXd best_x;
    Eigen::ArrayXd best_ll, best_lu, best_ye;
  };

  // Primal-dual interior point (Mehrotra predictor-corrector) in the scaled space; see IpmIterate for the slacks and
  // multipliers. The Newton system is [[P + sigma I, A'], [A, -W^-1]] with W_i = lam_u/s_u + lam_l/s_l, reduced by
  // ipmPrepare() (single-variable inequality rows folded into the x block) and factorized by its own LDL'
  // (QpLdl), so ADMM's matrix and factorization stay untouched for the fallback. Per iteration: residuals
  // and termination test, keep the best iterate, factorize the Newton system, predictor-corrector step. Returns
  // false (iterates untouched) when it does not converge.
  bool solveIpm(QpResult& res, std::chrono::steady_clock::time_point t0) {
    IpmIterate w;
    auto failed = [&](int iterations) {
      const bool best = w.best_x.size() == n_;
      const Eigen::VectorXd xs = best ? w.best_x : w.x;
      const Eigen::VectorXd ys = best ? Eigen::VectorXd((w.best_ye + w.best_lu - w.best_ll).matrix()) : w.y;
      ipm_last_x_ = D_.cwiseProduct(xs);
      ipm_last_y_ = ys.size() == m_ ? Eigen::VectorXd(E_.cwiseProduct(ys) / c_) : Eigen::VectorXd::Zero(m_);
      ipm_last_iterations_ = std::min(iterations, settings_.ipm_max_iter);
      return false;
    };
    ipmSplitRows(w);
    ipmPrepare(w.eq);
    ipmColdStart(w);
    bool converged = false, stopped = false, ask = static_cast<bool>(stop_test_);
    const bool timed = std::isfinite(settings_.time_limit);
    Residuals r;
    int it = 0;
    for (it = 1; it <= settings_.ipm_max_iter; ++it) {
      const double score = ipmResiduals(w, r);
      if (score <= 1.0) {
        converged = true;
        break;
      }
      if (ask && r.prim <= r.eps_prim && r.dual <= r.eps_dual) {  // QpSolver::setStopTest()
        const QpStopVerdict v = stop_test_(D_.cwiseProduct(w.x), w.dgap);
        if (v == QpStopVerdict::Stop) {
          stopped = true;
          break;
        }
        ask = v != QpStopVerdict::Never;
      }
      if (timed && secondsSince(t0) > settings_.time_limit) {
        ipmTimeLimit(res, w.x, w.y, r, it - 1);
        return true;
      }
      if (settings_.callback) {
        QpIterationLog e;
        e.method = QpMethod::InteriorPoint;
        e.iteration = it, e.primal_residual = r.prim, e.dual_residual = r.dual;
        e.gap = std::numeric_limits<double>::quiet_NaN();
        e.mu = w.ncomp > 0 ? w.gap / w.ncomp : 0.0, e.step = 1.0;
        settings_.callback(e);
      }
      if (!ipmKeepBest(w, r, score, it)) break;  // no progress for 8 iterations
      if (!ipmFactorizeNewtonSystem(w)) return failed(it);
      if (!ipmPredictorCorrectorStep(w)) return failed(it);
    }
    if (converged) {
      res.status = QpStatus::Solved;
      res.reason = "interior point: residuals and complementarity gap below tolerance";
    } else if (stopped) {
      res.status = QpStatus::Stopped;
      res.reason = cat("interior point: ended by the stop test at iteration ", it, " (residuals met, duality gap ",
                       w.dgap, ")");
    } else if (!ipmRestoreBest(res, w, r)) {
      return failed(it);
    }
    ipmStoreSolution(res, w, r, it);
    return true;
  }

  // Row data of the interior point as arrays: side masks, finite bounds, equality right-hand sides.
  void ipmSplitRows(IpmIterate& w) const {
    const Eigen::Index m = m_;
    w.eq.assign(static_cast<std::size_t>(m), 0);
    w.fu.resize(m), w.fl.resize(m), w.fe.resize(m), w.uf.resize(m), w.lf.resize(m), w.b.resize(m);
    for (Eigen::Index i = 0; i < m; ++i) {
      const std::size_t k = static_cast<std::size_t>(i);
      w.eq[k] = type_[k] == QpRowType::Equality;
      const bool hl = !w.eq[k] && std::isfinite(l_[i]), hu = !w.eq[k] && std::isfinite(u_[i]);
      w.fe[i] = w.eq[k] ? 1.0 : 0.0;
      w.fl[i] = hl ? 1.0 : 0.0;
      w.fu[i] = hu ? 1.0 : 0.0;
      w.lf[i] = hl ? l_[i] : 0.0;
      w.uf[i] = hu ? u_[i] : 0.0;
      w.b[i] = w.eq[k] ? 0.5 * (l_[i] + u_[i]) : 0.0;
    }
    w.ncomp = w.fu.sum() + w.fl.sum();
  }

  // Cold start at x = 0 with unit multipliers and slacks max(a_i'x - l_i, kSlack0) (u_i - a_i'x likewise); sizes the
  // work arrays (after ipmPrepare(), which fixes the reduced system's size).
  void ipmColdStart(IpmIterate& w) const {
    const Eigen::Index n = n_, m = m_;
    w.N = n + static_cast<Eigen::Index>(ipm_gen_.size());
    w.mg = ipm_gen_.size();
    for (Eigen::Index i = 0; i < m; ++i)
      if (ipm_fold_col_[static_cast<std::size_t>(i)] >= 0) w.fold_rows.push_back(static_cast<int>(i));
    const Eigen::Index N = w.N;
    w.x = Eigen::VectorXd::Zero(n), w.Ax = Eigen::VectorXd::Zero(m);
    w.sl = (w.fl > 0).select((w.Ax.array() - w.lf).max(IpmIterate::kSlack0), 1.0), w.ll = w.fl;
    w.su = (w.fu > 0).select((w.uf - w.Ax.array()).max(IpmIterate::kSlack0), 1.0), w.lu = w.fu;
    w.ye = Eigen::ArrayXd::Zero(m), w.W = Eigen::ArrayXd::Zero(m);
    w.y.resize(m), w.Px.resize(n), w.Aty.resize(n), w.rd.resize(n), w.rhs.resize(N), w.sol.resize(N), w.t.resize(m);
    w.hd.resize(n), w.dx.resize(n), w.dy.resize(m), w.corr.resize(N);
    for (Eigen::ArrayXd* a : {&w.ru, &w.rl, &w.rlc, &w.ruc, &w.ci, &w.dsl, &w.dsu, &w.dll, &w.dlu, &w.dye, &w.dsl_a,
                              &w.dsu_a, &w.dll_a, &w.dlu_a})
      a->resize(m);
    w.Einv = E_.cwiseInverse().array();
    w.Dinv = D_.cwiseInverse();
    w.cinv = 1.0 / c_;
    w.q_norm = w.Dinv.cwiseProduct(q_).lpNorm<Eigen::Infinity>();
  }

  // Residuals and complementarity gap at the current iterate, in unscaled units (the normalizers of residuals());
  // returns the termination score (<= 1: converged).
  double ipmResiduals(IpmIterate& w, Residuals& r) const {
    w.y = (w.ye + w.lu - w.ll).matrix();
    w.Px.noalias() = Pu_.selfadjointView<Eigen::Upper>() * w.x;
    w.Aty.noalias() = A_.transpose() * w.y;
    w.rd = w.Px + q_ + w.Aty;
    w.ru = w.fu * (w.Ax.array() + w.su - w.uf);
    w.rl = w.fl * (w.Ax.array() - w.sl - w.lf);
    const double prim = (w.Einv * w.ru.abs().max(w.rl.abs()).max((w.fe * (w.Ax.array() - w.b)).abs())).maxCoeff();
    w.gap = (w.su * w.lu + w.sl * w.ll).sum();
    r.prim = prim;
    r.prim_norm = (w.Einv * w.Ax.array()).abs().maxCoeff();
    r.dual = w.cinv * w.Dinv.cwiseProduct(w.rd).lpNorm<Eigen::Infinity>();
    r.dual_norm = w.cinv * std::max({w.Dinv.cwiseProduct(w.Px).lpNorm<Eigen::Infinity>(),
                                     w.Dinv.cwiseProduct(w.Aty).lpNorm<Eigen::Infinity>(), w.q_norm});
    r.eps_prim = settings_.eps_abs + settings_.eps_rel * r.prim_norm;
    r.eps_dual = settings_.eps_abs + settings_.eps_rel * r.dual_norm;
    const double xPx = w.cinv * w.x.dot(w.Px), qx = w.cinv * q_.dot(w.x);
    const double obj = 0.5 * xPx + qx;
    // the absolute duality gap of QpStatus::Solved (judge() applies it again on the unscaled data)
    // u'y+ + l'y- over the finite sides (uf, lf are 0 on infinite ones) and b'y on equality rows
    const Eigen::ArrayXd ya = w.y.array();
    const double support =
        w.cinv * ((ya.max(0.0) * w.uf).sum() + (ya.min(0.0) * w.lf).sum() + (w.fe * w.b * ya).sum());
    const double gap_tol = gapAbs() + gapRel() * std::max({std::abs(xPx), std::abs(qx), std::abs(support)});
    w.dgap = std::abs(xPx + qx + support);
    return std::max({r.prim / std::max(r.eps_prim, 1e-300), r.dual / std::max(r.eps_dual, 1e-300),
                     w.cinv * w.gap / (settings_.ipm_gap_tolerance * (1.0 + std::abs(obj))),
                     std::abs(xPx + qx + support) / std::max(gap_tol, 1e-300)});
  }

  // Remember the iterate when its score is the best so far; false when the best is 8 iterations old (stalled).
  static bool ipmKeepBest(IpmIterate& w, const Residuals& r, double score, int it) {
    if (score < w.best_score) {
      w.best_score = score;
      w.best_it = it;
      w.best_x = w.x, w.best_ll = w.ll, w.best_lu = w.lu, w.best_ye = w.ye, w.best_r = r;
    } else if (it - w.best_it >= 8) {
      return false;
    }
    return true;
  }

  // Diagonal values of the reduced Newton system from the barrier weights W, then its LDL' factorization; false
  // when it fails or the inertia is wrong (not n positive pivots: P is not positive semidefinite, and ADMM's
  // factorization will report it).
  bool ipmFactorizeNewtonSystem(IpmIterate& w) {
    const Eigen::Index n = n_;
    w.W = (w.lu / w.su + w.ll / w.sl).max(IpmIterate::kWMin).min(IpmIterate::kWMax);
    w.w_max = (w.fe > 0).select(0.0, w.W).maxCoeff();
    double* kv = ipm_Kp_.valuePtr();
    for (std::size_t g = 0; g < w.mg; ++g) {
      const int i = ipm_gen_[g];
      kv[ipm_diag_slot_[static_cast<std::size_t>(n) + g]] =
          w.eq[static_cast<std::size_t>(i)] ? -IpmIterate::kEqReg : -1.0 / w.W[i];
    }
    w.hd = ipm_hdiag_;
    for (const int i : w.fold_rows)
      w.hd[ipm_fold_col_[static_cast<std::size_t>(i)]] += w.W[i] * ipm_fold_a_[i] * ipm_fold_a_[i];
    // multi-nonzero folded rows: W_i a_i a_i' (diagonal into hd, pairs onto their slots' base values)
    for (std::size_t p = 0; p < ipm_mf_pair_slot_.size(); ++p) kv[ipm_mf_pair_slot_[p]] = ipm_mf_pair_base_[p];
    {
      const double* Av = A_.valuePtr();
      std::size_t p = 0;
      for (std::size_t r = 0; r < ipm_mf_rows_.size(); ++r) {
        const double Wi = w.W[ipm_mf_rows_[r]];
        for (int a = ipm_mf_ptr_[r]; a < ipm_mf_ptr_[r + 1]; ++a) {
          const double va = Av[ipm_mf_src_[static_cast<std::size_t>(a)]];
          w.hd[ipm_mf_col_[static_cast<std::size_t>(a)]] += Wi * va * va;
          for (int b = a + 1; b < ipm_mf_ptr_[r + 1]; ++b)
            kv[ipm_mf_pair_slot_[p++]] += Wi * va * Av[ipm_mf_src_[static_cast<std::size_t>(b)]];
        }
      }
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      const int sl = ipm_diag_slot_[static_cast<std::size_t>(j)];
      if (sl >= 0) kv[sl] = w.hd[j];
    }
    // eliminated columns (ipmFindEliminatedColumns()): their pivots h_j must be positive (the inertia), and each
    // row node gets -a^2 / h_j
    for (std::size_t e = 0; e < ipm_el_col_.size(); ++e) {
      const Eigen::Index ee = static_cast<Eigen::Index>(e);
      const double h = w.hd[ipm_el_col_[e]];
      if (!(h > 0.0)) return false;
      ipm_el_hinv_[ee] = 1.0 / h;
      ipm_el_ah_[ee] = ipm_el_a_[ee] * ipm_el_hinv_[ee];
      kv[ipm_diag_slot_[static_cast<std::size_t>(n + ipm_el_gen_[e])]] -= ipm_el_a_[ee] * ipm_el_ah_[ee];
    }
    const bool factored = ipm_ldl_.factorize(ipm_Kp_);
    ++numeric_count_;
    ++factorizations_in_solve_;
    if (!factored) return false;
    return ipm_ldl_.positivePivots() == n - static_cast<Eigen::Index>(ipm_el_col_.size());
  }

  // Mehrotra's step: an affine-scaling predictor gives the centering sigma = (mu_aff / mu)^3, the corrector aims at
  // sigma mu with the predictor's second-order term, and the iterate moves kFrac of the way to the boundary.
  // False when the step vanishes or is not finite.
  bool ipmPredictorCorrectorStep(IpmIterate& w) {
    const double mu = w.ncomp > 0 ? w.gap / w.ncomp : 0.0;
    w.ruc = -w.su * w.lu;
    w.rlc = -w.sl * w.ll;
    ipmNewtonDirection(w);
    const double a_aff = ipmStepToBoundary(w);
    const double gap_aff = ((w.su + a_aff * w.dsu) * (w.lu + a_aff * w.dlu) + (w.sl + a_aff * w.dsl) * (w.ll + a_aff * w.dll)).sum();
    const double mu_aff = w.ncomp > 0 ? gap_aff / w.ncomp : 0.0;
    const double sig = mu > 0 ? std::pow(std::clamp(mu_aff / mu, 0.0, 1.0), 3) : 0.0;
    w.dsl_a = w.dsl, w.dsu_a = w.dsu, w.dll_a = w.dll, w.dlu_a = w.dlu;
    w.ruc = w.fu * (sig * mu - w.su * w.lu - w.dsu_a * w.dlu_a);
    w.rlc = w.fl * (sig * mu - w.sl * w.ll - w.dsl_a * w.dll_a);
    ipmNewtonDirection(w);
    const double a = std::min(1.0, IpmIterate::kFrac * ipmStepToBoundary(w));
    if (!(a > 1e-10) || !w.sol.allFinite()) return false;
    w.x += a * w.dx;
    w.sl += a * w.dsl;
    w.su += a * w.dsu;
    w.ll += a * w.dll;
    w.lu += a * w.dlu;
    w.ye += a * w.dye;
    w.Ax.noalias() = A_ * w.x;
    return true;
  }

  // Newton direction for the complementarity targets ruc (s_u lam_u rows) and rlc (s_l lam_l rows): solve the
  // reduced system, recover the slack and multiplier steps, and refine once against the unregularized equations
  // when W is badly spread (near the solution).
  void ipmNewtonDirection(IpmIterate& w) {
    const Eigen::Index n = n_;
    w.ci = w.fu * (w.ruc / w.su + w.lu / w.su * w.ru) + w.fl * (-w.rlc / w.sl + w.ll / w.sl * w.rl);
    w.rhs.head(n) = -w.rd;
    for (std::size_t g = 0; g < w.mg; ++g) {
      const int i = ipm_gen_[g];
      w.rhs[n + static_cast<Eigen::Index>(g)] = w.eq[static_cast<std::size_t>(i)] ? w.b[i] - w.Ax[i] : -w.ci[i] / w.W[i];
    }
    for (const int i : w.fold_rows)  // folded bound row: A_b' W_b (-c / W)
      w.rhs[ipm_fold_col_[static_cast<std::size_t>(i)]] -= ipm_fold_a_[i] * w.ci[i];
    {
      const double* Av = A_.valuePtr();
      for (std::size_t r = 0; r < ipm_mf_rows_.size(); ++r) {
        const double c = w.ci[ipm_mf_rows_[r]];
        for (int a = ipm_mf_ptr_[r]; a < ipm_mf_ptr_[r + 1]; ++a)
          w.rhs[ipm_mf_col_[static_cast<std::size_t>(a)]] -= Av[ipm_mf_src_[static_cast<std::size_t>(a)]] * c;
      }
    }
    w.sol = w.rhs;
    ipmSolveReduced(w.sol);
    for (int refine = 0;; ++refine) {
      w.dx = w.sol.head(n);
      w.t.noalias() = A_ * w.dx;
      w.dye.setZero();
      for (std::size_t g = 0; g < w.mg; ++g) {
        const int i = ipm_gen_[g];
        if (w.eq[static_cast<std::size_t>(i)]) w.dye[i] = w.sol[n + static_cast<Eigen::Index>(g)];
      }
      w.dsu = w.fu * (-w.ru - w.t.array());
      w.dlu = w.fu * (w.ruc - w.lu * w.dsu) / w.su;
      w.dsl = w.fl * (w.t.array() + w.rl);
      w.dll = w.fl * (w.rlc - w.ll * w.dsl) / w.sl;
      w.dy = (w.dye + w.dlu - w.dll).matrix();
      if (refine == IpmIterate::kRefine || w.w_max < 1e8) break;
      // Iterative refinement: the multipliers of inequality rows are exact functions of dx, so only the
      // stationarity rows and the equality rows leave a residual.
      w.corr.head(n) = -w.rd - Pu_.selfadjointView<Eigen::Upper>() * w.dx - A_.transpose() * w.dy;
      for (std::size_t g = 0; g < w.mg; ++g) {
        const int i = ipm_gen_[g];
        w.corr[n + static_cast<Eigen::Index>(g)] = w.eq[static_cast<std::size_t>(i)] ? w.b[i] - w.Ax[i] - w.t[i] : 0.0;
      }
      if (w.corr.lpNorm<Eigen::Infinity>() <= 1e-9 * (1.0 + w.rhs.lpNorm<Eigen::Infinity>())) break;
      ipmSolveReduced(w.corr);
      w.sol.head(n) = w.dx + w.corr.head(n);
      for (std::size_t g = 0; g < w.mg; ++g)
        w.sol[n + static_cast<Eigen::Index>(g)] = w.dye[ipm_gen_[g]] + w.corr[n + static_cast<Eigen::Index>(g)];
    }
  }

  // Largest step in (0, 1] that keeps every slack and multiplier non-negative (inert sides have a zero step).
  static double ipmStepToBoundary(const IpmIterate& w) {
    // The same value as (dv < 0).select(-v / dv, 1).minCoeff() (v > 0), dividing only where the quotient may be a
    // new minimum: for dv < 0, -v / dv < a is -v > a dv, tested with a margin of 1e-15 that covers the roundings
    // of both sides, so that no candidate is missed and the minimum is over the same rounded quotients. The test
    // is branch-free and rarely true (this runs twice per iteration over every row).
    auto maxStep = [](const Eigen::ArrayXd& v, const Eigen::ArrayXd& dv) {
      double a = 1.0;
      const double* pv = v.data();
      const double* pd = dv.data();
      for (Eigen::Index i = 0, n = v.size(); i < n; ++i) {
        const double d = pd[i];
        if ((d < 0.0) & (-pv[i] > a * (1.0 + 1e-15) * d)) a = std::min(a, -pv[i] / d);
      }
      return a;
    };
    return std::min({1.0, maxStep(w.sl, w.dsl), maxStep(w.su, w.dsu), maxStep(w.ll, w.dll), maxStep(w.lu, w.dlu)});
  }

  // Not converged: fall back to the best iterate when its score is within inaccurate_factor (SolvedInaccurate);
  // false otherwise.
  bool ipmRestoreBest(QpResult& res, IpmIterate& w, Residuals& r) const {
    if (!(w.best_score <= settings_.inaccurate_factor)) return false;
    w.x = w.best_x, w.ll = w.best_ll, w.lu = w.best_lu, w.ye = w.best_ye, r = w.best_r;
    w.Ax = A_ * w.x;
    res.status = QpStatus::SolvedInaccurate;
    res.reason = cat("interior point: stalled or iteration limit ", settings_.ipm_max_iter,
                             " reached; residuals and gap within ", settings_.inaccurate_factor, "x the tolerances");
    return true;
  }

  // Adopt the interior point's solution as the solver's iterate (x, y, z = Pi(Ax)) and report it unscaled.
  void ipmStoreSolution(QpResult& res, IpmIterate& w, const Residuals& r, int it) {
    w.y = (w.ye + w.lu - w.ll).matrix();
    x_ = w.x;
    y_ = w.y;
    z_ = w.Ax.cwiseMax(l_).cwiseMin(u_);
    res.iterations = res.interior_point_iterations = std::min(it, settings_.ipm_max_iter);
    res.primal_residual = r.prim;
    res.dual_residual = r.dual;
    res.rho = rho_;
    res.x = D_.cwiseProduct(x_);
    res.y = E_.cwiseProduct(y_) * w.cinv;
    res.objective = w.cinv * (0.5 * x_.dot(Pu_.selfadjointView<Eigen::Upper>() * x_) + q_.dot(x_));
    res.factorizations = factorizations_in_solve_;
  }

  // Interior point stopped by the time limit: report its current iterate (scaled x, y) without touching the
  // solver's iterates (an interior iterate is a poor warm start for ADMM).
  void ipmTimeLimit(QpResult& res, const Eigen::VectorXd& x, const Eigen::VectorXd& y, const Residuals& r,
                    int iterations) {
    res.status = QpStatus::TimeLimit;
    res.reason = cat("time limit ", settings_.time_limit, " s reached after ", iterations,
                             " interior-point iterations (primal residual ", r.prim, ", dual residual ", r.dual, ")");
    res.iterations = iterations;
    res.primal_residual = r.prim;
    res.dual_residual = r.dual;
    res.rho = rho_;
    res.x = D_.cwiseProduct(x);
    res.y = E_.cwiseProduct(y) / c_;
    res.objective = (0.5 * x.dot(Pu_.selfadjointView<Eigen::Upper>() * x) + q_.dot(x)) / c_;
    res.factorizations = factorizations_in_solve_;
  }

  // Interior point's reduced KKT system (see ipmPrepare()).
  QpLdl ipm_ldl_;
  bool ipm_analyzed_ = false;
  std::vector<int> ipm_gen_, ipm_gpos_, ipm_fold_col_;  // general rows; row -> general index (-1: folded);
                                                        // column of each folded row (-1: not folded or empty)
  std::vector<int> ipm_key_gen_, ipm_key_p_outer_, ipm_key_p_inner_, ipm_key_a_outer_, ipm_key_a_inner_;  // the
                                                // general rows and P, A patterns of the analyzed reduced system
  std::vector<int> ipm_perm_;                   // reduced index -> position in the fill-reducing order
  SpMat ipm_Kp_;                                // permuted reduced KKT matrix (upper triangle)
  std::vector<int> ipm_diag_slot_;              // slot of each diagonal entry (reduced, unpermuted index)
  std::vector<int> ipm_p_slot_, ipm_a_slot_;    // slot of each P storage entry (-1: diagonal), each A entry (-1: folded)
  Eigen::VectorXd ipm_hdiag_, ipm_fold_a_, ipm_rp_;
  // folded rows with 2 .. kIpmFoldMaxNonzeros entries: rows, their entries by row (pointers, columns, index in A's
  // storage), the slot of each pair of entries in ipm_Kp_ and its value before the rows' W a a' (P's or 0)
  std::vector<int> ipm_mf_rows_, ipm_mf_ptr_, ipm_mf_col_, ipm_mf_src_, ipm_mf_pair_slot_;
  std::vector<double> ipm_mf_pair_base_;
  // columns eliminated in closed form (ipmFindEliminatedColumns()): the column, the general index of its one
  // general row, its entry's index in A's storage, that row's position in the order; its entry a, a / h and 1 / h
  std::vector<int> ipm_el_col_, ipm_el_gen_, ipm_el_src_, ipm_el_rowpos_;
  Eigen::VectorXd ipm_el_a_, ipm_el_ah_, ipm_el_hinv_;
  QpOrderingMemory ipm_memory_;                 // the last ordering, when QpSettings::ordering_memory is empty
  Eigen::VectorXd ipm_last_x_, ipm_last_y_;     // unscaled last iterate of a non-converged solve
  QpStopTest stop_test_;                        // the caller's stop test (QpSolver::setStopTest()), or empty
  int ipm_last_iterations_ = 0;
};

}  // namespace vkc::detail

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic pop
#endif
