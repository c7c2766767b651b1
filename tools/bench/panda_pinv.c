/* panda_pinv.c - the Panda path's 6x7 pose task (panda_pinv.h). */
#include "panda_pinv.h"

sbik_status panda_pinv_setup(sbik_solver *s, int warm)
{
    sbik_status st = sbik_solver_init(s, PANDA_DOF, NULL);
    if (st == SBIK_OK) st = sbik_solver_add_equality(s, 6, SBIK_R(2.0), NULL);
    if (st == SBIK_OK) st = sbik_solver_set_safety(s, 0);
    if (st == SBIK_OK) st = sbik_solver_set_warm_start(s, warm);
    return st;
}

sbik_status panda_pinv_feed(const panda_world *w, const sbik_chain *c, sbik_real t, sbik_solver *s)
{
    panda_target des;
    sbik_real Rd[9], twist[6];
    panda_path(w, t, &des);
    panda_desired_rotation(w, &des, Rd, twist + 3);
    for (int i = 0; i < 3; i++) twist[i] = des.v[i];
    return sbik_chain_feed_pose(s, 0, c, PANDA_DOF + 1, des.p, Rd, twist);
}

sbik_status panda_pinv_step(sbik_solver *s, sbik_real qdot[PANDA_DOF], sbik_report *report)
{
    return sbik_solver_step(s, PANDA_DT, qdot, report);
}
