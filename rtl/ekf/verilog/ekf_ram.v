// Simple dual-port RAM (one write port, one registered read port with enable): block RAM.
module ekf_ram #(
    parameter AW = 9
) (
    input  wire          clk,
    input  wire          we,
    input  wire [AW-1:0] waddr,
    input  wire [31:0]   wdata,
    input  wire          re,
    input  wire [AW-1:0] raddr,
    output reg  [31:0]   q
);
    reg [31:0] mem [0:(1 << AW) - 1];
    integer i;
    initial begin
        for (i = 0; i < (1 << AW); i = i + 1) mem[i] = 32'd0;
        q = 32'd0;
    end
    always @(posedge clk) begin
        if (we) mem[waddr] <= wdata;
        if (re) q <= mem[raddr];
    end
endmodule
