// Where a module is in its raster stream. The stream starts with the slot that carries `in_first`
// and then advances on every enabled cycle (real element or, after the last one, a flush slot).
// The module's own output is `lag` slots behind its input: out_x/out_y name the output pixel of the
// current slot and out_valid is high for exactly width*height slots.
module harris_stream_position #(
    parameter integer INDEX_BITS = 22
) (
    input  wire                  clk,
    input  wire                  rst,
    input  wire                  ce,
    input  wire                  clear,
    input  wire                  in_first,
    input  wire [10:0]           width,
    input  wire [10:0]           height,
    input  wire [INDEX_BITS-1:0] lag,
    output wire                  active,
    output wire [INDEX_BITS-1:0] in_index,
    output wire [10:0]           in_col,
    output wire                  out_valid,
    output wire                  out_first,
    output wire                  out_last,
    output wire [10:0]           out_x,
    output wire [10:0]           out_y
);
    reg                  running = 1'b0;
    reg                  emitting = 1'b0;
    reg [INDEX_BITS-1:0] next_index = {INDEX_BITS{1'b0}};
    reg [10:0]           next_col = 11'd0;
    reg [10:0]           next_x = 11'd0;
    reg [10:0]           next_y = 11'd0;

    assign active = in_first | running;
    assign in_index = in_first ? {INDEX_BITS{1'b0}} : next_index;
    assign in_col = in_first ? 11'd0 : next_col;
    wire out_begin = active && (in_index == lag);
    wire out_on = out_begin | emitting;
    assign out_x = out_begin ? 11'd0 : next_x;
    assign out_y = out_begin ? 11'd0 : next_y;
    assign out_valid = out_on && (out_y < height);
    assign out_first = out_begin;
    assign out_last = out_valid && (out_x == width - 11'd1) && (out_y == height - 11'd1);

    always @(posedge clk) begin
        if (rst || clear) begin
            running <= 1'b0;
            emitting <= 1'b0;
            next_index <= {INDEX_BITS{1'b0}};
            next_col <= 11'd0;
            next_x <= 11'd0;
            next_y <= 11'd0;
        end else if (ce && active) begin
            running <= 1'b1;
            next_index <= in_index + 1'b1;
            next_col <= (in_col == width - 11'd1) ? 11'd0 : in_col + 11'd1;
            if (out_on) begin
                emitting <= 1'b1;
                // Rows stop counting at `height` so a long flush cannot wrap back into the frame.
                if (out_x == width - 11'd1) begin
                    next_x <= 11'd0;
                    next_y <= (out_y == height) ? out_y : out_y + 11'd1;
                end else begin
                    next_x <= out_x + 11'd1;
                    next_y <= out_y;
                end
            end
        end
    end
endmodule
