/* An external controller in C: the paper's joint PID (Figure 10, Table 5) served over
 * ZeroMQ to a uvmms run (docs/external-control.md).
 *
 *   ./joint_pid_client ENDPOINT [ENDPOINT ...]
 *
 * connects one REP socket per endpoint (one arm's joint controller each) and answers the
 * master until every endpoint has sent END. The law, with e = q_d - q and the integrator I:
 *
 *   tau = sat(kp e + ki I + kd (qd_d - qd), +-tau_max)   (OUTPUTS: I unchanged)
 *   I   = I + e h                                        (STEP)
 *
 * written term for term as uvmms_control/control_kernels.py, so a lock-step run equals the
 * in-process one bit for bit (build without FMA contraction: -ffp-contract=off).
 * Exit code 0 when every run completed, 1 when one ended failed, 2 on a usage or
 * transport error. Build: gcc -O2 -ffp-contract=off joint_pid_client.c -lzmq
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <zmq.h>

#include "uvmms_bridge.h"

#define MAX_JOINTS 16
#define MAX_VARS 256
#define MAX_MSG (UVMB_HEADER_SIZE + 8 * MAX_VARS)

typedef struct {
    void *sock;
    const char *endpoint;
    int ended;  /* 0 running, 1 completed, 2 failed */
    int L;      /* joints */
    double kp[MAX_JOINTS], ki[MAX_JOINTS], kd[MAX_JOINTS], tau_max[MAX_JOINTS], I[MAX_JOINTS];
    int iq[MAX_JOINTS], iqd[MAX_JOINTS], iqr[MAX_JOINTS], iqdr[MAX_JOINTS];  /* input positions */
} arm_pid;

/* "<prefix>_<l>" -> l (1-based), else 0 */
static int joint_index(const char *name, const char *prefix) {
    size_t n = strlen(prefix);
    if (strncmp(name, prefix, n) != 0 || name[n] != '_') return 0;
    char *end;
    long l = strtol(name + n + 1, &end, 10);
    return (*end == '\0' && l >= 1 && l <= MAX_JOINTS) ? (int)l : 0;
}

/* HELLO: the variable table (frame 2) and the parameter values (frame 1). 0 on success. */
static int setup(arm_pid *a, const char *text, size_t len, const double *values, uint32_t n,
                 char *why, size_t why_len) {
    char buf[16384], kind[32], name[128];
    int np = 0, ni = 0;
    if (len >= sizeof buf) { snprintf(why, why_len, "HELLO table too long"); return -1; }
    memcpy(buf, text, len);
    buf[len] = '\0';
    memset(a->iq, -1, sizeof a->iq);
    a->L = 0;
    for (char *line = strtok(buf, "\n"); line; line = strtok(NULL, "\n")) {
        if (sscanf(line, "%31s %127s", kind, name) != 2) continue;
        if (strcmp(kind, "parameter") == 0) {
            if ((uint32_t)np >= n) { snprintf(why, why_len, "HELLO: more parameters than values"); return -1; }
            double v = values[np++];
            int l;
            if ((l = joint_index(name, "kp"))) a->kp[l - 1] = v;
            else if ((l = joint_index(name, "ki"))) a->ki[l - 1] = v;
            else if ((l = joint_index(name, "kd"))) a->kd[l - 1] = v;
            else if ((l = joint_index(name, "tau_max"))) a->tau_max[l - 1] = v;
            else if ((l = joint_index(name, "I0"))) a->I[l - 1] = v;
        } else if (strcmp(kind, "input") == 0) {
            int l;
            if ((l = joint_index(name, "q"))) a->iq[l - 1] = ni;
            else if ((l = joint_index(name, "qd"))) a->iqd[l - 1] = ni;
            else if ((l = joint_index(name, "q_d"))) a->iqr[l - 1] = ni;
            else if ((l = joint_index(name, "qd_d"))) a->iqdr[l - 1] = ni;
            else { snprintf(why, why_len, "input %s is not served by this client", name); return -1; }
            ni++;
        } else if (strcmp(kind, "output") == 0) {
            int l = joint_index(name, "tau");
            if (!l) { snprintf(why, why_len, "output %s is not served by this client", name); return -1; }
            if (l > a->L) a->L = l;
        }
    }
    return 0;
}

static void torque(const arm_pid *a, const double *u, double *tau) {
    for (int j = 0; j < a->L; j++) {
        double t = a->kp[j] * (u[a->iqr[j]] - u[a->iq[j]]) + a->ki[j] * a->I[j]
                   + a->kd[j] * (u[a->iqdr[j]] - u[a->iqd[j]]);
        double lo = -a->tau_max[j], hi = a->tau_max[j];
        t = t > lo ? t : lo;  /* max(t, -limit) */
        tau[j] = t < hi ? t : hi;  /* min(., limit) */
    }
}

static void advance(arm_pid *a, const double *u, double h) {
    for (int j = 0; j < a->L; j++) a->I[j] = a->I[j] + (u[a->iqr[j]] - u[a->iq[j]]) * h;
}

static int reply(void *sock, const uvmb_header *req, uint16_t kind, const double *v, uint32_t n,
                 const char *text) {
    unsigned char out[MAX_MSG];
    uvmb_header h = *req;
    h.kind = kind;
    h.h = 0.0;
    h.n = n;
    h.flags = 0;
    memcpy(out, &h, sizeof h);
    if (n) memcpy(out + sizeof h, v, 8 * (size_t)n);
    int more = text ? ZMQ_SNDMORE : 0;
    if (zmq_send(sock, out, sizeof h + 8 * (size_t)n, more) < 0) return -1;
    if (text && zmq_send(sock, text, strlen(text), 0) < 0) return -1;
    return 0;
}

/* One request on a's socket. 0 on success, -1 on a transport error. */
static int serve_one(arm_pid *a) {
    unsigned char msg[MAX_MSG];
    char text[16384], why[256];
    int n = zmq_recv(a->sock, msg, sizeof msg, 0);
    if (n < 0) return -1;
    size_t tlen = 0;
    int more = 0;
    size_t sz = sizeof more;
    zmq_getsockopt(a->sock, ZMQ_RCVMORE, &more, &sz);
    while (more) {  /* frame 2 (HELLO's table); anything after it is dropped */
        int m = zmq_recv(a->sock, text + tlen, sizeof text - 1 - tlen, 0);
        if (m < 0) return -1;
        tlen += (size_t)m < sizeof text - 1 - tlen ? (size_t)m : sizeof text - 1 - tlen;
        zmq_getsockopt(a->sock, ZMQ_RCVMORE, &more, &sz);
    }
    uvmb_header h;
    if (n < UVMB_HEADER_SIZE || n > (int)sizeof msg) {
        memset(&h, 0, sizeof h);
        memcpy(h.magic, "UVMB", 4);
        h.version = UVMB_VERSION;
        return reply(a->sock, &h, UVMB_ERROR, NULL, 0, "request shorter than the header");
    }
    memcpy(&h, msg, sizeof h);
    double u[MAX_VARS];
    memcpy(u, msg + sizeof h, 8 * (size_t)(h.n < MAX_VARS ? h.n : MAX_VARS));
    double tau[MAX_JOINTS];
    switch (h.kind) {
    case UVMB_HELLO:
        if (setup(a, text, tlen, u, h.n, why, sizeof why) != 0) return reply(a->sock, &h, UVMB_ERROR, NULL, 0, why);
        return reply(a->sock, &h, UVMB_HELLO, NULL, 0, NULL);
    case UVMB_OUTPUTS:
        torque(a, u, tau);
        return reply(a->sock, &h, UVMB_OUTPUTS, tau, (uint32_t)a->L, NULL);
    case UVMB_STEP:
        advance(a, u, h.h);
        return reply(a->sock, &h, UVMB_STEP, NULL, 0, NULL);
    case UVMB_END:
        a->ended = h.flags ? 2 : 1;
        return reply(a->sock, &h, UVMB_END, NULL, 0, NULL);
    default:
        return reply(a->sock, &h, UVMB_ERROR, NULL, 0, "unknown request kind");
    }
}

int main(int argc, char **argv) {
    if (argc < 2 || argc - 1 > 64) {
        fprintf(stderr, "usage: %s ENDPOINT [ENDPOINT ...]\n", argv[0]);
        return 2;
    }
    int n = argc - 1;
    void *ctx = zmq_ctx_new();
    arm_pid *arms = calloc((size_t)n, sizeof *arms);
    zmq_pollitem_t items[64];
    for (int i = 0; i < n; i++) {
        arms[i].endpoint = argv[i + 1];
        arms[i].sock = zmq_socket(ctx, ZMQ_REP);
        int linger = 1000;
        zmq_setsockopt(arms[i].sock, ZMQ_LINGER, &linger, sizeof linger);
        if (zmq_connect(arms[i].sock, argv[i + 1]) != 0) {
            fprintf(stderr, "%s: cannot connect: %s\n", argv[i + 1], zmq_strerror(zmq_errno()));
            return 2;
        }
        items[i].socket = arms[i].sock;
        items[i].events = ZMQ_POLLIN;
    }
    int running = n, failed = 0;
    while (running > 0) {
        if (zmq_poll(items, n, -1) < 0) { fprintf(stderr, "poll: %s\n", zmq_strerror(zmq_errno())); return 2; }
        for (int i = 0; i < n; i++) {
            if (!(items[i].revents & ZMQ_POLLIN) || arms[i].ended) continue;
            if (serve_one(&arms[i]) != 0) {
                fprintf(stderr, "%s: %s\n", arms[i].endpoint, zmq_strerror(zmq_errno()));
                return 2;
            }
            if (arms[i].ended) {
                running--;
                failed |= arms[i].ended == 2;
                items[i].events = 0;
            }
        }
    }
    for (int i = 0; i < n; i++) zmq_close(arms[i].sock);
    zmq_ctx_term(ctx);
    free(arms);
    return failed ? 1 : 0;
}
