/// A line vertex: position and colour, laid out for a vertex buffer.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default, PartialEq, bytemuck::Pod, bytemuck::Zeroable)]
pub struct LineVertex {
    pub position: [f32; 3],
    pub color: [f32; 3],
}

/// The three axes from the origin as a line list: x red, y green, z blue.
pub fn axes(length: f32) -> Vec<LineVertex> {
    let mut lines = Vec::with_capacity(6);
    for axis in 0..3 {
        let mut end = [0.0; 3];
        end[axis] = length;
        let mut color = [0.0; 3];
        color[axis] = 1.0;
        lines.push(LineVertex {
            position: [0.0; 3],
            color,
        });
        lines.push(LineVertex {
            position: end,
            color,
        });
    }
    lines
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn three_coloured_lines_from_the_origin() {
        let lines = axes(2.0);
        assert_eq!(lines.len(), 6);
        for (axis, pair) in lines.chunks(2).enumerate() {
            assert_eq!(pair[0].position, [0.0; 3]);
            assert_eq!(pair[1].position[axis], 2.0);
            assert_eq!(pair[0].color[axis], 1.0);
            assert_eq!(pair[0].color, pair[1].color);
        }
    }
}
