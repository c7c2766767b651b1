/*
 * names_internal.h - the scalar-typed names of the functions the library's
 * sources share (declared in the headers of src/), as include/sbik/sbik_names.h gives
 * them to the public ones: the archive defines no global symbol without its
 * type's prefix, so the double and the float archive can be linked into one
 * program and a mismatched caller meets no internal name by accident. A
 * function added to a header of src/ gets its line here; `make check`
 * (tools/names/check_names.sh) names any that lacks one.
 */
#ifndef SBIK_NAMES_INTERNAL_H
#define SBIK_NAMES_INTERNAL_H

#include "sbik/sbik_names.h"

/* method_internal.h */
#define sbik_method_apply SBIK_SCALAR_NAME(method_apply)

/* method_walk.h */
#define sbik_method_plan_errors SBIK_SCALAR_NAME(method_plan_errors)
#define sbik_method_walk_tree SBIK_SCALAR_NAME(method_walk_tree)
#define sbik_method_walk_one SBIK_SCALAR_NAME(method_walk_one)
#define sbik_method_tree_any SBIK_SCALAR_NAME(method_tree_any)
#define sbik_method_one_any SBIK_SCALAR_NAME(method_one_any)
#define sbik_method_consider SBIK_SCALAR_NAME(method_consider)

/* solver_internal.h */
#define sbik_enumerate SBIK_SCALAR_NAME(enumerate)
#define sbik_reference_install SBIK_SCALAR_NAME(reference_install)
#define sbik_enumeration_work SBIK_SCALAR_NAME(enumeration_work)
#define sbik_period_commit SBIK_SCALAR_NAME(period_commit)
#define sbik_shape SBIK_SCALAR_NAME(shape)
#define sbik_tree_build SBIK_SCALAR_NAME(tree_build)
#define sbik_tree_chosen_tasks SBIK_SCALAR_NAME(tree_chosen_tasks)
#define sbik_tree_mask_of SBIK_SCALAR_NAME(tree_mask_of)
#define sbik_tree_worst SBIK_SCALAR_NAME(tree_worst)

/* svd_internal.h */
#define sbik_damping_fraction SBIK_SCALAR_NAME(damping_fraction)
#define sbik_nullspace_of SBIK_SCALAR_NAME(nullspace_of)
#define sbik_svd_factor SBIK_SCALAR_NAME(svd_factor)
#define sbik_svd_factor_from SBIK_SCALAR_NAME(svd_factor_from)
#define sbik_svd_reorthonormalise SBIK_SCALAR_NAME(svd_reorthonormalise)
#define sbik_damping_at_least SBIK_SCALAR_NAME(damping_at_least)
#define sbik_pinv_times SBIK_SCALAR_NAME(pinv_times)
#define sbik_pinv_times_factor SBIK_SCALAR_NAME(pinv_times_factor)

/* rowspace_internal.h */
#define sbik_lq SBIK_SCALAR_NAME(lq)
#define sbik_lq_bounded SBIK_SCALAR_NAME(lq_bounded)
#define sbik_lq_map SBIK_SCALAR_NAME(lq_map)
#define sbik_lq_min_singular_bound SBIK_SCALAR_NAME(lq_min_singular_bound)
#define sbik_lq_singular_interval SBIK_SCALAR_NAME(lq_singular_interval)

/* rowspace_lq.h: the every-size instance (rowspace_any.c) */
#define sbik_lq_any SBIK_SCALAR_NAME(lq_any)
#define sbik_lq_bound_any SBIK_SCALAR_NAME(lq_bound_any)
#define sbik_lq_interval_any SBIK_SCALAR_NAME(lq_interval_any)

/* chain_internal.h */
#define sbik_chain_ready SBIK_SCALAR_NAME(chain_ready)
#define sbik_chain_unit3 SBIK_SCALAR_NAME(chain_unit3)

/* chain_text_internal.h, decimal.h */
#define sbik_chain_parse_traced SBIK_SCALAR_NAME(chain_parse_traced)
#define sbik_decimal_read SBIK_SCALAR_NAME(decimal_read)
#define sbik_decimal_binary64 SBIK_SCALAR_NAME(decimal_binary64)
#define sbik_decimal_binary32 SBIK_SCALAR_NAME(decimal_binary32)

#endif /* SBIK_NAMES_INTERNAL_H */
