// A profile's figures as the server's `hello` sends them (docs/protocol.md: the match object's
// `field`, `robot_radius`, `ball_radius` and `camera`), for the modules that draw to scale; and a
// state record, for the modules that show one.

export const LEGGED = {
  field: {
    length: 6.0, width: 4.0, goal_width: 0.8, goal_depth: 0.25, margin: 0.3,
    goal_area_depth: 0.65, goal_area_width: 1.3, centre_circle_radius: 0.18,
  },
  robot_radius: 0.15, ball_radius: 0.0425,
  camera: { field_of_view: 0.99, range: 3.5, frame_rate: 30 },
};

export const MIDSIZE = {
  field: {
    length: 12.0, width: 8.0, goal_width: 2.0, goal_depth: 0.5, margin: 1.0,
    goal_area_depth: 0.75, goal_area_width: 3.5, centre_circle_radius: 1.0,
  },
  robot_radius: 0.25, ball_radius: 0.11,
  camera: { field_of_view: Math.PI / 2, range: 6.0, frame_rate: 25 },
};

/**
 * A state record as the match log writes it (docs/log.md) and, with `seq` and `sent_at` added,
 * as the server's `state` message sends it (docs/protocol.md): a fresh copy each call. Home's
 * robot 1 leads and robot 2 runs its assignment, near the ball; away's robot 1 is in fallback,
 * leading nobody, and its robot 2 is penalised.
 */
export function stateRecord() {
  return {
    type: 'state', t: 61.25, phase: 'playing', half: 1, half_left: 538.75, game_left: 1138.75,
    pause_left: 0, score: [1, 0], ball: [0.52, -0.31],
    robots: [
      { team: 0, number: 1, active: true, penalised: false, crashed: false,
        pose: [-2.7, 0, 0], belief: [-2.68, 0.03, 0.01], ball_belief: [0.5, -0.3],
        play: 'Balanced', role: 'Goalkeeper', action: 'move', fallback: false, leader: 1 },
      { team: 0, number: 2, active: true, penalised: false, crashed: false,
        pose: [0.3, -0.3, 0.2], belief: [0.31, -0.28, 0.2], ball_belief: null,
        play: 'Balanced', role: 'Striker', action: 'dribble', fallback: false, leader: 1 },
      { team: 1, number: 1, active: true, penalised: false, crashed: false,
        pose: [2.7, 0.1, 3.14], belief: [2.7, 0.1, 3.14], ball_belief: [0.6, -0.2],
        play: 'Hold', role: 'Keeper', action: 'seek', fallback: true, leader: null },
      { team: 1, number: 2, active: false, penalised: true, crashed: false,
        pose: [1, 2.2, -1.57], belief: [1, 2.2, -1.57], ball_belief: null,
        play: null, role: null, action: 'stand', fallback: false, leader: null },
    ],
    teams: [
      { team: 0, playbook: 'cmpack_legged.play', play: 'Balanced', leader: 1, fallback: [],
        timeout_used: false,
        network: { sent: 400, rate_capped: 0, delivered: 812, lost: 5, blacked_out: 3,
          overflowed: 1, mean_latency: 0.05, last_delivery: 61.21 } },
      { team: 1, playbook: 'clockwork.play', play: 'Hold', leader: null, fallback: [1],
        timeout_used: true,
        network: { sent: 0, rate_capped: 0, delivered: 0, lost: 0, blacked_out: 0,
          overflowed: 0, mean_latency: 0, last_delivery: null } },
    ],
  };
}

/** The same record as the server's `state` message: the record with `seq` and `sent_at`. */
export function stateMessage(record = stateRecord()) {
  return { type: 'state', seq: 1234, sent_at: 1718000000.123456, ...record };
}
