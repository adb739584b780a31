// What the npm `fold` library (the FOLD format's reference JavaScript) reads in each FOLD file named on the
// command line; prints one JSON summary per file. Used by tests/test_origami_simulator.py.
//   node tests/fold_js_summary.js a.fold b.fold      (the `fold` package on NODE_PATH)
"use strict";
const fs = require("fs");
const FOLD = require("fold");

function summary(path) {
  const fold = JSON.parse(fs.readFileSync(path, "utf8"));
  // a copy through the library's own JSON writer must read back the same
  const again = JSON.parse(FOLD.convert.toJSON(fold));
  // the edges the library derives from the faces alone (and which of them are boundaries)
  const derived = FOLD.convert.faces_vertices_to_edges({ faces_vertices: fold.faces_vertices });
  // vertex adjacency from the edges (Origami Simulator builds it this way before splitting cut edges)
  const adjacency = FOLD.convert.edges_vertices_to_vertices_vertices_unsorted({
    vertices_coords: fold.vertices_coords, edges_vertices: fold.edges_vertices });
  const assignments = {};
  for (const [name, filter] of [["M", "mountainEdges"], ["V", "valleyEdges"], ["F", "flatEdges"],
    ["B", "boundaryEdges"], ["U", "unassignedEdges"], ["C", "cutEdges"], ["J", "joinEdges"]]) {
    assignments[name] = FOLD.filter[filter](fold).length;
  }
  return {
    path,
    vertices: FOLD.filter.numVertices(fold),
    edges: FOLD.filter.numEdges(fold),
    faces: FOLD.filter.numFaces(fold),
    assignments,
    fold_angles: fold.edges_foldAngle,
    round_trip: FOLD.filter.numEdges(again) === FOLD.filter.numEdges(fold)
      && JSON.stringify(again.edges_foldAngle) === JSON.stringify(fold.edges_foldAngle)
      && JSON.stringify(again.faces_vertices) === JSON.stringify(fold.faces_vertices),
    derived_edges: derived.edges_vertices.length,
    derived_boundary_edges: derived.edges_assignment.filter((a) => a === "B").length,
    vertices_with_neighbours: adjacency.vertices_vertices.filter((n) => n && n.length > 0).length,
  };
}

console.log(JSON.stringify(process.argv.slice(2).map(summary)));
