/* link_check.c: a C program that links libswarm_flight.a through include/swarm_flight.h and
 * calls every exported function, printing its inputs and outputs (%.17g), one call per line:
 *
 *   <name> <status> <inputs...> | <outputs...>
 *
 * The Rust test tests/flight_ffi.rs builds the library, compiles and links this program, runs
 * it, and recomputes every line with swarm-model itself. Build by hand:
 *
 *   cc -std=c99 -Wall -Wextra -Werror -Iinclude tests/link_check.c \
 *      target/release/libswarm_flight.a -lm -o link_check
 */
#include <math.h>
#include <stdio.h>

#include "swarm_flight.h"

static void print(const double *v, int n) {
    for (int k = 0; k < n; k++) {
        printf(" %.17g", v[k]);
    }
}

static const double PI = 3.14159265358979323846;

/* The paper's nominal chief: 500 km circular, i = 45 deg, theta = 45 deg (hybrid elements). */
static void nominal_chief(double theta_rad, double chief[6]) {
    const double r = 6878137.0;
    chief[0] = r;
    chief[1] = 0.0;
    chief[2] = sqrt(3.986004418e14 * r);
    chief[3] = 0.3;
    chief[4] = 45.0 * PI / 180.0;
    chief[5] = theta_rad;
}

static void deputy_state(int k, double deputy[6]) {
    const double u = (double)((k * 7919 + 13) % 1000) / 500.0 - 1.0;
    deputy[0] = 400.0 * u;
    deputy[1] = -300.0 + 50.0 * u;
    deputy[2] = 120.0 * u;
    deputy[3] = 1e-3 * u;
    deputy[4] = -0.2 * u;
    deputy[5] = 0.05 * u;
}

int main(void) {
    const SwarmModel models[3] = {
        {SWARM_GRAVITY_KEPLER, SWARM_ATMOSPHERE_NONE, SWARM_DRAG_VELOCITY_EXACT, 0.0},
        {SWARM_GRAVITY_J2, SWARM_ATMOSPHERE_NONE, SWARM_DRAG_VELOCITY_EXACT, 0.0},
        {SWARM_GRAVITY_J2, SWARM_ATMOSPHERE_EXPONENTIAL_SMOOTH, SWARM_DRAG_VELOCITY_EXACT, 0.11},
    };
    double chief[6], deputy[6], out[6], v[3], dv[3];

    /* Derivatives under each model. */
    for (int m = 0; m < 3; m++) {
        nominal_chief(PI / 4.0, chief);
        int32_t s = swarm_chief_derivative(&models[m], chief, out);
        printf("chief_derivative %d %d", s, m);
        print(chief, 6);
        printf(" |");
        print(out, 6);
        printf("\n");
        for (int k = 0; k < 4; k++) {
            deputy_state(k, deputy);
            s = swarm_relative_derivative(&models[m], chief, 0.11 + 0.01 * k, deputy, out);
            printf("relative_derivative %d %d %.17g", s, m, 0.11 + 0.01 * k);
            print(chief, 6);
            print(deputy, 6);
            printf(" |");
            print(out, 6);
            printf("\n");
        }
    }

    /* Every law's burn. */
    for (int law = 0; law < 8; law++) {
        const SwarmBurnLaw l = {law, SWARM_KEPLERIAN_FRAME_PAPER, INFINITY};
        nominal_chief(PI / 4.0, chief);
        deputy_state(law, deputy);
        int32_t s = swarm_burn(&models[1], &l, chief, deputy, v, dv);
        printf("burn %d %d", s, law);
        print(chief, 6);
        print(deputy, 6);
        printf(" |");
        print(v, 3);
        print(dv, 3);
        printf("\n");
    }

    /* The re-burn decision over two orbits: Eq. 41 at theta = 0 and 180 deg, every crossing. */
    {
        const SwarmBurnLaw l = {7, SWARM_KEPLERIAN_FRAME_PAPER, INFINITY};
        const double thetas[2] = {0.0, PI};
        SwarmReburnSchedule schedule;
        int32_t s = swarm_reburn_schedule_init(&schedule, thetas, 2, 1, PI / 4.0);
        printf("reburn_schedule_init %d\n", s);
        double theta = PI / 4.0;
        for (int k = 1; k <= 1300; k++) {
            /* The feed gives the angle in [0, 2 pi); the loop unwraps it. */
            const double wrapped = fmod(PI / 4.0 + 0.01 * k, 2.0 * PI);
            theta = swarm_unwrap_angle(theta, wrapped);
            nominal_chief(theta, chief);
            deputy_state(k, deputy);
            int32_t due = -1;
            s = swarm_reburn_decide(&schedule, &models[1], &l, chief, deputy, &due, v, dv);
            if (s != SWARM_OK || due != 0) {
                printf("reburn_decide %d %d %.17g", s, due, wrapped);
                print(chief, 6);
                print(deputy, 6);
                printf(" |");
                print(v, 3);
                print(dv, 3);
                printf("\n");
            }
        }
    }

    /* Errors are status codes. */
    {
        const SwarmBurnLaw bad_law = {8, SWARM_KEPLERIAN_FRAME_PAPER, INFINITY};
        const SwarmModel bad_model = {7, SWARM_ATMOSPHERE_NONE, SWARM_DRAG_VELOCITY_EXACT, 0.0};
        nominal_chief(PI / 4.0, chief);
        deputy_state(0, deputy);
        printf("error null %d\n", swarm_chief_derivative(&models[1], 0, out));
        printf("error bad_law %d\n", swarm_burn(&models[1], &bad_law, chief, deputy, v, dv));
        printf("error bad_model %d\n", swarm_chief_derivative(&bad_model, chief, out));
        double low[6];
        nominal_chief(PI / 4.0, low);
        low[0] = 6.3e6;
        printf("error below_surface %d\n", swarm_chief_derivative(&models[2], low, out));
        low[0] = NAN;
        printf("error degenerate %d\n", swarm_chief_derivative(&models[1], low, out));
        const double bad_theta[1] = {7.0};
        SwarmReburnSchedule schedule;
        printf("error bad_theta %d\n", swarm_reburn_schedule_init(&schedule, bad_theta, 1, 1, 0.0));
    }
    return 0;
}
