//! GPU renderer of the 3D view (wgpu): terrain, wind-shear cylinders, pheromone heatmap, paths.
