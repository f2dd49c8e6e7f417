// A profile's figures as the server's `hello` sends them (docs/protocol.md: the match object's
// `field`, `robot_radius`, `ball_radius` and `camera`), for the modules that draw to scale.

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
