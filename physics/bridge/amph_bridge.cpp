// SPDX-License-Identifier: MIT
// amphibox — the Box2D 2.4.1 bridge: the one file that includes Box2D.
// SI at the API, Box2D units inside: 1 unit = 1 cm (AMPH_B2_LENGTH), 1 unit of
// mass = 1 g (AMPH_B2_MASS), seconds. Derived scales are below; nothing else in
// the project converts units for Box2D.
#include "amph_bridge.h"

#include <box2d/box2d.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <new>

namespace {

constexpr double L = AMPH_B2_LENGTH;          // length
constexpr double M = AMPH_B2_MASS;            // mass
constexpr double F = M * L;                   // force: kg m/s^2 -> g cm/s^2
constexpr double T = M * L * L;               // torque and inertia
constexpr int kMaxBodies = 32;
constexpr int kMaxJoints = 16;
constexpr int kMaxShapes = 128;

}  // namespace

/* Box2D 2.4.1 keeps a body's swept pose, its accumulated force, a fixture's
   broad-phase proxies and two of the world's step flags private; the free
   step below (amph_bw_step) must read and write exactly those. A pointer to
   a private member may be named in an explicit template instantiation
   ([temp.explicit]: access checking does not apply to the names in it), and
   the friend function defined there hands it out. Nothing else uses them. */
template <typename Tag, typename Tag::type Member> struct expose {
    friend typename Tag::type member(Tag) { return Member; }
};
#define AMPH_EXPOSE(NAME, CLASS, TYPE, FIELD)                                                                     \
    struct NAME {                                                                                                   \
        using type = TYPE;                                                                                          \
        friend type member(NAME);                                                                                   \
    };                                                                                                              \
    template struct expose<NAME, &CLASS::FIELD>
AMPH_EXPOSE(body_xf, b2Body, b2Transform b2Body::*, m_xf);
AMPH_EXPOSE(body_sweep, b2Body, b2Sweep b2Body::*, m_sweep);
AMPH_EXPOSE(body_v, b2Body, b2Vec2 b2Body::*, m_linearVelocity);
AMPH_EXPOSE(body_w, b2Body, float b2Body::*, m_angularVelocity);
AMPH_EXPOSE(body_force, b2Body, b2Vec2 b2Body::*, m_force);
AMPH_EXPOSE(body_torque, b2Body, float b2Body::*, m_torque);
AMPH_EXPOSE(body_inv_mass, b2Body, float b2Body::*, m_invMass);
AMPH_EXPOSE(body_inv_I, b2Body, float b2Body::*, m_invI);
AMPH_EXPOSE(body_flags, b2Body, uint16 b2Body::*, m_flags);
AMPH_EXPOSE(fixture_proxies, b2Fixture, b2FixtureProxy *b2Fixture::*, m_proxies);
AMPH_EXPOSE(fixture_nproxies, b2Fixture, int32 b2Fixture::*, m_proxyCount);
AMPH_EXPOSE(world_solve_toi, b2World, void (b2World::*)(const b2TimeStep &), SolveTOI);
AMPH_EXPOSE(world_inv_dt0, b2World, float b2World::*, m_inv_dt0);
AMPH_EXPOSE(world_new_contacts, b2World, bool b2World::*, m_newContacts);
AMPH_EXPOSE(world_step_complete, b2World, bool b2World::*, m_stepComplete);
#undef AMPH_EXPOSE

struct amph_bw {
    b2World world;
    b2Body *body[kMaxBodies];
    int nbody = 0;
    b2Joint *joint[kMaxJoints];
    int njoint = 0;
    int nshape = 0;
    b2Fixture *shape[kMaxShapes];
    double ox = 0.0;  // world x (m) of Box2D's origin
    bool free_steps = true; // amph_bw_step may take the free step
    long free_taken = 0;    // free steps taken
    bool moved = false;     // amph_bw_set_body moved a body: contacts to find
    // each shape's box at the pose it was last synchronised at (free step)
    b2Transform box_xf[kMaxShapes];
    b2AABB box[kMaxShapes];
    bool box_known[kMaxShapes] = {};
    explicit amph_bw(b2Vec2 g) : world(g) {}
};

/* Box2D 2.4.1 times every step and every phase of it with b2Timer
   (gettimeofday through the vDSO) to fill b2World::GetProfile(); amphibox
   reads no profile, and on this robot the timer calls were 43 % of a step
   (perf, tests/amph_bench). These definitions take the place of the
   library's: the executable's dynamic symbols come before libbox2d.so's,
   and the library's own calls go through its PLT, so they bind here (ELF
   interposition, as a malloc replacement does). The profile then reads
   zero, which amph_bw_profile_step_ms lets a test check. */
b2Timer::b2Timer() {}
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const { return 0.0f; }

static b2Vec2 to_b2(const amph_bw *w, double x, double y) {
    return b2Vec2((float)((x - w->ox) * L), (float)(y * L));
}

extern "C" {

amph_bw *amph_bw_create(double gx, double gy) {
    amph_bw *w = new (std::nothrow) amph_bw(b2Vec2((float)(gx * L), (float)(gy * L)));
    if (!w) return nullptr;
    w->world.SetAllowSleeping(false);
    return w;
}

void amph_bw_destroy(amph_bw *w) { delete w; }

void amph_bw_set_gravity(amph_bw *w, double gx, double gy) {
    w->world.SetGravity(b2Vec2((float)(gx * L), (float)(gy * L)));
}

static bool body_ok(const amph_bw *w, int body) { return body >= 0 && body < w->nbody; }

static int add(amph_bw *w, b2Body *b) {
    if (!b) return -1;
    if (w->nbody == kMaxBodies) {
        w->world.DestroyBody(b);
        return -1;
    }
    w->body[w->nbody] = b;
    return w->nbody++;
}

int amph_bw_add_static_body(amph_bw *w) {
    b2BodyDef bd;
    bd.type = b2_staticBody;
    bd.position = to_b2(w, 0.0, 0.0);
    return add(w, w->world.CreateBody(&bd));
}

int amph_bw_add_static_box(amph_bw *w, double cx, double cy, double hw, double hh, double friction) {
    if (!(hw > 0.0) || !(hh > 0.0)) return -1;
    b2BodyDef bd;
    bd.type = b2_staticBody;
    bd.position = to_b2(w, cx, cy);
    if (!(hw * L > b2_linearSlop) || !(hh * L > b2_linearSlop)) return -1;
    int id = add(w, w->world.CreateBody(&bd));
    if (id < 0) return id;
    b2PolygonShape box;
    box.SetAsBox((float)(hw * L), (float)(hh * L));
    b2FixtureDef fd;
    fd.shape = &box;
    fd.friction = (float)friction;
    b2Fixture *f = w->nshape < kMaxShapes ? w->body[id]->CreateFixture(&fd) : nullptr;
    if (!f) {
        w->world.DestroyBody(w->body[id]);
        w->nbody--;
        return -1;
    }
    w->shape[w->nshape++] = f;
    return id;
}

int amph_bw_add_body(amph_bw *w, double x, double y, double a, double mass, double cx, double cy, double I) {
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position = to_b2(w, x, y);
    bd.angle = (float)a;
    bd.allowSleep = false;
    b2Body *b = w->world.CreateBody(&bd);
    int id = add(w, b);
    if (id < 0) return id;
    b2MassData md;
    md.mass = (float)(mass * M);
    md.center = b2Vec2((float)(cx * L), (float)(cy * L));
    md.I = (float)((I + mass * (cx * cx + cy * cy)) * T);  // about the body origin
    b->SetMassData(&md);
    return id;
}


// Attaches a collision-only shape (no density: the body keeps the mass it
// was given) and returns its shape index.
static int attach_shape(amph_bw *w, int body, const b2Shape *shape, double friction, int group) {
    b2Body *b = w->body[body];
    b2MassData keep;
    b->GetMassData(&keep);
    b2FixtureDef fd;
    fd.shape = shape;
    fd.density = 0.0f;
    fd.friction = (float)friction;
    fd.filter.groupIndex = (int16)group;
    fd.userData.pointer = (uintptr_t)w->nshape + 1; // the shape's index, for the free step's boxes
    if (w->nshape == kMaxShapes) return -1;
    b2Fixture *f = b->CreateFixture(&fd);
    if (b->GetType() == b2_dynamicBody) b->SetMassData(&keep);
    if (!f) return -1;
    w->shape[w->nshape] = f;
    return w->nshape++;
}

// 1 when Box2D can make a polygon of v[0..n): at least three points that
// its welding (points closer than half a linear slop are one) leaves apart,
// and not all on one line. Box2D asserts (aborts) on anything less.
static bool polygon_ok(const b2Vec2 *v, int n) {
    b2Vec2 u[b2_maxPolygonVertices];
    int m = 0;
    const float weld = 0.5f * b2_linearSlop;
    for (int i = 0; i < n; i++) {
        bool unique = std::isfinite(v[i].x) && std::isfinite(v[i].y);
        for (int j = 0; j < m && unique; j++) unique = b2DistanceSquared(v[i], u[j]) >= weld * weld;
        if (unique) u[m++] = v[i];
    }
    if (m < 3) return false;
    float area2 = 0.0f;
    for (int i = 0; i < m; i++) area2 += b2Cross(u[i], u[(i + 1) % m]);
    return std::fabs(area2) > 4.0f * weld * weld;
}

int amph_bw_add_polygon(amph_bw *w, int body, const double (*pts)[2], int n, double friction, int group) {
    if (!body_ok(w, body) || n < 3 || n > b2_maxPolygonVertices) return -1;
    b2Vec2 v[b2_maxPolygonVertices];
    for (int i = 0; i < n; i++) v[i] = b2Vec2((float)(pts[i][0] * L), (float)(pts[i][1] * L));
    if (!polygon_ok(v, n)) return -1;
    b2PolygonShape poly;
    poly.Set(v, n);
    return attach_shape(w, body, &poly, friction, group);
}

int amph_bw_add_circle(amph_bw *w, int body, double cx, double cy, double r, double friction, int group) {
    if (!body_ok(w, body) || !(r > 0.0)) return -1;
    b2CircleShape c;
    c.m_p = b2Vec2((float)(cx * L), (float)(cy * L));
    c.m_radius = (float)(r * L);
    return attach_shape(w, body, &c, friction, group);
}

static int add_joint(amph_bw *w, b2Joint *j) {
    if (!j) return -1;
    if (w->njoint == kMaxJoints) {
        w->world.DestroyJoint(j);
        return -1;
    }
    w->joint[w->njoint] = j;
    return w->njoint++;
}

int amph_bw_add_hinge(amph_bw *w, int a, int b, double x, double y) {
    if (!body_ok(w, a) || !body_ok(w, b) || a == b) return -1;
    b2RevoluteJointDef jd;
    jd.Initialize(w->body[a], w->body[b], to_b2(w, x, y));
    jd.collideConnected = false;
    return add_joint(w, w->world.CreateJoint(&jd));
}

void amph_bw_set_friction(amph_bw *w, int shape, double friction) {
    if (shape < 0 || shape >= w->nshape || !w->shape[shape]) return;
    b2Fixture *f = w->shape[shape];
    f->SetFriction((float)friction);
    // contacts keep the friction mixed when they began: mix it again
    for (b2ContactEdge *e = f->GetBody()->GetContactList(); e; e = e->next) {
        b2Contact *c = e->contact;
        if (c->GetFixtureA() == f || c->GetFixtureB() == f)
            c->SetFriction(b2MixFriction(c->GetFixtureA()->GetFriction(), c->GetFixtureB()->GetFriction()));
    }
}

int amph_bw_touching(const amph_bw *w, int shape, double *vt) {
    if (shape < 0 || shape >= w->nshape || !w->shape[shape]) return 0;
    const b2Fixture *f = w->shape[shape];
    const b2Body *b = f->GetBody();
    int touching = 0;
    for (const b2ContactEdge *e = b->GetContactList(); e; e = e->next) {
        const b2Contact *c = e->contact;
        if (!c->IsTouching() || (c->GetFixtureA() != f && c->GetFixtureB() != f)) continue;
        const b2Fixture *other = c->GetFixtureA() == f ? c->GetFixtureB() : c->GetFixtureA();
        if (other->GetBody()->GetType() != b2_staticBody) continue;
        b2WorldManifold m;
        c->GetWorldManifold(&m);
        const int n = c->GetManifold()->pointCount;
        for (int k = 0; k < n; k++) {
            b2Vec2 v = b->GetLinearVelocityFromWorldPoint(m.points[k]);
            double t = (double)(v.x * -m.normal.y + v.y * m.normal.x) / L;
            if (!touching || std::fabs(t) > std::fabs(*vt)) *vt = t;
            touching = 1;
        }
    }
    return touching;
}

void amph_bw_apply_force(amph_bw *w, int body, double fx, double fy, double px, double py) {
    w->body[body]->ApplyForce(b2Vec2((float)(fx * F), (float)(fy * F)), to_b2(w, px, py), true);
}

void amph_bw_apply_impulse(amph_bw *w, int body, double jx, double jy, double px, double py, double ang) {
    b2Body *b = w->body[body];
    b->ApplyLinearImpulse(b2Vec2((float)(jx * F), (float)(jy * F)), to_b2(w, px, py), true);
    b->ApplyAngularImpulse((float)(ang * T), true);
}

void amph_bw_apply_torque(amph_bw *w, int body, double t) { w->body[body]->ApplyTorque((float)(t * T), true); }

void amph_bw_set_velocity(amph_bw *w, int body, double vx, double vy, double av) {
    w->body[body]->SetLinearVelocity(b2Vec2((float)(vx * L), (float)(vy * L)));
    w->body[body]->SetAngularVelocity((float)av);
}

/* The free step: b2World::Step where there is nothing to solve (no joints,
   no contacts and none pending), without the island solver's machinery
   (its stack allocations, constraint set-up and position iterations), in
   the same float operations in the same order, so that the world after it
   is bit for bit the one Box2D's step leaves (the determinism test holds
   its hash). b2World::Step's contact update has no contact to update; each
   moving body is then an island of one, integrated as b2Island::Solve and
   b2Body::SynchronizeTransform do it (gravity, force and torque, damping,
   Box2D's speed clamps, the pose); the rest is Box2D's own code, called
   as b2World::Step calls it: the bodies' fixtures synchronised with the
   broad phase, new contacts found, time of impact solved for them, the
   forces cleared and 1/dt kept for warm starting. */
namespace {

/* b2Body::SynchronizeFixtures and b2Fixture::Synchronize, for an awake
   body: each proxy's box over the step (its boxes at the pose before and
   after), moved in the broad phase where Box2D's rules say. The box at the
   pose before is the one found at the last step's end when that pose is
   the same, bit for bit (it is, but after b2World::ShiftOrigin). */
void synchronize_fixtures(amph_bw *w, b2Body *b, b2BroadPhase *bp) {
    const b2Sweep &sw = b->*member(body_sweep{});
    b2Transform xf1;
    xf1.q.Set(sw.a0);
    xf1.p = sw.c0 - b2Mul(xf1.q, sw.localCenter);
    const b2Transform &xf2 = b->GetTransform();
    for (b2Fixture *f = b->GetFixtureList(); f; f = f->GetNext()) {
        b2FixtureProxy *px = f->*member(fixture_proxies{});
        const uintptr_t id = f->GetUserData().pointer;
        for (int32 i = 0; i < f->*member(fixture_nproxies{}); i++) {
            b2AABB a1, a2;
            const int k = id > 0 && id <= (uintptr_t)w->nshape && px[i].childIndex == 0 ? (int)id - 1 : -1;
            if (k >= 0 && w->box_known[k] && std::memcmp(&w->box_xf[k], &xf1, sizeof xf1) == 0) a1 = w->box[k];
            else f->GetShape()->ComputeAABB(&a1, xf1, px[i].childIndex);
            f->GetShape()->ComputeAABB(&a2, xf2, px[i].childIndex);
            if (k >= 0) w->box_xf[k] = xf2, w->box[k] = a2, w->box_known[k] = true;
            px[i].aabb.Combine(a1, a2);
            const b2Vec2 displacement = a2.GetCenter() - a1.GetCenter();
            bp->MoveProxy(px[i].proxyId, px[i].aabb, displacement);
        }
    }
}

bool free_step(amph_bw *w, float h, int vel_iters, int pos_iters) {
    b2World &world = w->world;
    if (world.GetJointCount() != 0 || world.GetContactCount() != 0 || world.*member(world_new_contacts{}) ||
        !(world.*member(world_step_complete{})) || world.GetSubStepping() || !(h > 0.0f))
        return false;
    for (b2Body *b = world.GetBodyList(); b; b = b->GetNext())
        if (b->GetType() == b2_kinematicBody || (b->GetType() == b2_dynamicBody && (!b->IsAwake() || !b->IsEnabled())))
            return false;
    b2TimeStep step;
    step.dt = h;
    step.velocityIterations = vel_iters;
    step.positionIterations = pos_iters;
    step.inv_dt = 1.0f / h;
    step.dtRatio = world.*member(world_inv_dt0{}) * h;
    step.warmStarting = world.GetWarmStarting();
    const b2Vec2 gravity = world.GetGravity();
    for (b2Body *b = world.GetBodyList(); b; b = b->GetNext()) {
        if (b->GetType() != b2_dynamicBody) continue;
        b2Sweep &sw = b->*member(body_sweep{});
        b2Vec2 v = b->*member(body_v{});
        float om = b->*member(body_w{});
        sw.c0 = sw.c;
        sw.a0 = sw.a;
        // b2Island::Solve: integrate the velocities, damp them
        v += h * (b->*member(body_inv_mass{})) * (b->GetGravityScale() * b->GetMass() * gravity + b->*member(body_force{}));
        om += h * (b->*member(body_inv_I{})) * (b->*member(body_torque{}));
        v *= 1.0f / (1.0f + h * b->GetLinearDamping());
        om *= 1.0f / (1.0f + h * b->GetAngularDamping());
        // integrate the positions, within Box2D's clamps
        const b2Vec2 translation = h * v;
        if (b2Dot(translation, translation) > b2_maxTranslationSquared) {
            const float ratio = b2_maxTranslation / translation.Length();
            v *= ratio;
        }
        const float rotation = h * om;
        if (rotation * rotation > b2_maxRotationSquared) {
            const float ratio = b2_maxRotation / b2Abs(rotation);
            om *= ratio;
        }
        b2Vec2 c = sw.c;
        float a = sw.a;
        c += h * v;
        a += h * om;
        sw.c = c;
        sw.a = a;
        b->*member(body_v{}) = v;
        b->*member(body_w{}) = om;
        // b2Body::SynchronizeTransform
        b2Transform &xf = b->*member(body_xf{});
        xf.q.Set(sw.a);
        xf.p = sw.c - b2Mul(xf.q, sw.localCenter);
    }
    // b2World::Solve's end: the broad phase follows the bodies, and new
    // contacts are found; then b2World::Step's end
    b2ContactManager &cm = const_cast<b2ContactManager &>(world.GetContactManager());
    for (b2Body *b = world.GetBodyList(); b; b = b->GetNext())
        if (b->GetType() == b2_dynamicBody) synchronize_fixtures(w, b, &cm.m_broadPhase);
    cm.FindNewContacts();
    if (world.GetContactCount() == 0) {
        /* b2World::SolveTOI over no contacts: it clears each body's island
           flag (b2Body::e_islandFlag, 0x0001 in b2_body.h) and time of
           impact, and finds nothing */
        for (b2Body *b = world.GetBodyList(); b; b = b->GetNext()) {
            b->*member(body_flags{}) &= (uint16)~0x0001u;
            (b->*member(body_sweep{})).alpha0 = 0.0f;
        }
    } else if (world.GetContinuousPhysics()) {
        (world.*member(world_solve_toi{}))(step);
    }
    world.*member(world_inv_dt0{}) = step.inv_dt;
    if (world.GetAutoClearForces()) world.ClearForces();
    return true;
}

}  // namespace

void amph_bw_step(amph_bw *w, double dt, int vel_iters, int pos_iters) {
    if (w->free_steps && free_step(w, (float)dt, vel_iters, pos_iters)) {
        w->free_taken++;
        return;
    }
    w->world.Step((float)dt, vel_iters, pos_iters);
}

void amph_bw_set_free_steps(amph_bw *w, int on) { w->free_steps = on != 0; }

long amph_bw_free_step_count(const amph_bw *w) { return w->free_taken; }

double amph_bw_profile_step_ms(const amph_bw *w) {
    const b2Profile &p = w->world.GetProfile();
    return (double)p.step + (double)p.collide + (double)p.solve + (double)p.solveTOI;
}

void amph_bw_follow(amph_bw *w, int focus_body, double reach) {
    double x = (double)w->body[focus_body]->GetPosition().x / L;
    if (std::fabs(x) <= reach) return;
    w->world.ShiftOrigin(b2Vec2((float)(x * L), 0.0f));
    w->ox += x;
}

void amph_bw_set_body(amph_bw *w, int body, double x, double y, double a, double vx, double vy, double av) {
    /* as a step leaves a body (b2Island::Solve, b2Body::SynchronizeTransform,
       b2Body::SynchronizeFixtures): the sweep from the pose before to this
       one, and the broad phase told of the move; the new contacts are found
       by amph_bw_update_contacts */
    b2Body *b = w->body[body];
    b2Sweep &sw = b->*member(body_sweep{});
    b2Transform &xf = b->*member(body_xf{});
    sw.c0 = sw.c;
    sw.a0 = sw.a;
    xf.q.Set((float)a);
    xf.p = to_b2(w, x, y);
    sw.a = (float)a;
    sw.c = b2Mul(xf, sw.localCenter);
    b->*member(body_v{}) = b2Vec2((float)(vx * L), (float)(vy * L));
    b->*member(body_w{}) = (float)av;
    synchronize_fixtures(w, b, &const_cast<b2ContactManager &>(w->world.GetContactManager()).m_broadPhase);
    w->moved = true;
}

void amph_bw_nudge_body(amph_bw *w, int body, double dx, double dy, double da, double vx, double vy, double av) {
    /* the pose moved within the step's own sweep: the broad phase's fat
       boxes (b2_aabbExtension) hold a move this small until the next step
       synchronizes them from the sweep it starts with */
    b2Body *b = w->body[body];
    b2Sweep &sw = b->*member(body_sweep{});
    b2Transform &xf = b->*member(body_xf{});
    sw.a += (float)da;
    sw.c += b2Vec2((float)(dx * L), (float)(dy * L));
    xf.q.Set(sw.a);
    xf.p = sw.c - b2Mul(xf.q, sw.localCenter);
    b->*member(body_v{}) = b2Vec2((float)(vx * L), (float)(vy * L));
    b->*member(body_w{}) = (float)av;
}

void amph_bw_update_contacts(amph_bw *w) {
    b2ContactManager &cm = const_cast<b2ContactManager &>(w->world.GetContactManager());
    if (w->moved) cm.FindNewContacts();
    w->moved = false;
    /* each contact's manifold at the bodies' poses (b2World::Step's first
       act): which of them touch */
    if (w->world.GetContactCount() > 0) cm.Collide();
}

int amph_bw_contact_count(const amph_bw *w) { return w->world.GetContactCount(); }

int amph_bw_touching_count(const amph_bw *w) {
    int n = 0;
    for (const b2Contact *c = w->world.GetContactList(); c; c = c->GetNext()) n += c->IsTouching() && c->IsEnabled();
    return n;
}

void amph_bw_body(const amph_bw *w, int body, amph_body_state *o) {
    const b2Body *b = w->body[body];
    b2Vec2 p = b->GetPosition(), c = b->GetWorldCenter(), v = b->GetLinearVelocity();
    o->x = p.x / L + w->ox;
    o->y = p.y / L;
    o->angle = b->GetAngle();
    o->cx = c.x / L + w->ox;
    o->cy = c.y / L;
    o->vx = v.x / L;
    o->vy = v.y / L;
    o->w = b->GetAngularVelocity();
}

void amph_bw_world_point(const amph_bw *w, int body, double lx, double ly, double *x, double *y) {
    // In double, from the body's float pose, so that small offsets keep their precision.
    const b2Body *b = w->body[body];
    double a = b->GetAngle(), c = std::cos(a), s = std::sin(a);
    b2Vec2 p = b->GetPosition();
    *x = p.x / L + w->ox + c * lx - s * ly;
    *y = p.y / L + s * lx + c * ly;
}

void amph_bw_point_velocity(const amph_bw *w, int body, double px, double py, double *vx, double *vy) {
    const b2Body *b = w->body[body];
    b2Vec2 c = b->GetWorldCenter(), v = b->GetLinearVelocity();
    double om = b->GetAngularVelocity();
    double rx = px - (c.x / L + w->ox), ry = py - c.y / L;
    *vx = v.x / L - om * ry;
    *vy = v.y / L + om * rx;
}

void amph_bw_global_init(void) {
    // b2Contact's shape registry is filled on the first contact; make one here.
    amph_bw *w = amph_bw_create(0.0, -9.81);
    if (!w) return;
    amph_bw_add_static_box(w, 0.0, -0.5, 1.0, 0.5, 0.5);
    int b = amph_bw_add_body(w, 0.0, 0.005, 0.0, 0.01, 0.0, 0.0, 1e-7);
    amph_bw_add_circle(w, b, 0.0, 0.0, 0.01, 0.5, 0);
    const double sq[4][2] = {{-0.01, -0.01}, {0.01, -0.01}, {0.01, 0.01}, {-0.01, 0.01}};
    int b2 = amph_bw_add_body(w, 0.05, 0.005, 0.0, 0.01, 0.0, 0.0, 1e-7);
    amph_bw_add_polygon(w, b2, sq, 4, 0.5, 0);
    amph_bw_step(w, 1e-3, 8, 3);
    amph_bw_destroy(w);
}

}  // extern "C"
